// A minimal JSON writer for the tools' --json output: objects, arrays, numbers, strings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {

class JsonWriter {
   public:
    JsonWriter &begin_object(const char *key = nullptr);
    JsonWriter &end_object();
    JsonWriter &begin_array(const char *key = nullptr);
    JsonWriter &end_array();
    JsonWriter &value(const char *key, const std::string &v);
    JsonWriter &value(const char *key, const char *v) { return value(key, std::string(v)); }
    JsonWriter &value(const char *key, double v);
    JsonWriter &value(const char *key, uint64_t v);
    JsonWriter &value(const char *key, uint32_t v) { return value(key, uint64_t(v)); }
    JsonWriter &value(const char *key, int v) { return value(key, double(v)); }
    JsonWriter &value(const char *key, bool v);
    const std::string &str() const { return out_; }

   private:
    void key(const char *k);
    std::string out_;
    std::vector<bool> first_;
};

// A JSON string literal of s; ill-formed UTF-8 becomes U+FFFD, so the result is always valid.
std::string json_escape(const std::string &s);

}  // namespace hso_tools
