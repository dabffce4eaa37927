#include "json_writer.h"

#include <cmath>
#include <cstdio>

namespace hso_tools {

std::string json_escape(const std::string &s) {
    std::string o = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += char(c);
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
        } else {
            o += char(c);
        }
    }
    return o + "\"";
}

void JsonWriter::key(const char *k) {
    if (!first_.empty()) {
        if (!first_.back()) out_ += ", ";
        first_.back() = false;
    }
    if (k) out_ += json_escape(k) + ": ";
}

JsonWriter &JsonWriter::begin_object(const char *k) {
    key(k);
    out_ += "{";
    first_.push_back(true);
    return *this;
}
JsonWriter &JsonWriter::end_object() {
    out_ += "}";
    first_.pop_back();
    return *this;
}
JsonWriter &JsonWriter::begin_array(const char *k) {
    key(k);
    out_ += "[";
    first_.push_back(true);
    return *this;
}
JsonWriter &JsonWriter::end_array() {
    out_ += "]";
    first_.pop_back();
    return *this;
}
JsonWriter &JsonWriter::value(const char *k, const std::string &v) {
    key(k);
    out_ += json_escape(v);
    return *this;
}
JsonWriter &JsonWriter::value(const char *k, double v) {
    key(k);
    if (!std::isfinite(v)) {
        out_ += "null";
        return *this;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    out_ += buf;
    return *this;
}
JsonWriter &JsonWriter::value(const char *k, uint64_t v) {
    key(k);
    out_ += std::to_string(v);
    return *this;
}
JsonWriter &JsonWriter::value(const char *k, bool v) {
    key(k);
    out_ += v ? "true" : "false";
    return *this;
}

}  // namespace hso_tools
