#include "common/core/json_writer.h"

#include <cmath>
#include <cstdio>

namespace hso_tools {

namespace {

// The bytes at s[i]: how many make one well-formed UTF-8 sequence (Unicode's Table 3-7: no
// overlong forms, no surrogates, nothing above U+10FFFF), or, if they do not, how many form its
// longest valid-looking start ("maximal subpart"; at least 1).
struct Utf8Step {
    size_t length;
    bool valid;
};

Utf8Step utf8_step(const std::string &s, size_t i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) return {1, true};
    size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;  // overlong below
        if (c == 0xED) hi = 0x9F;  // surrogates above
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;  // overlong below
        if (c == 0xF4) hi = 0x8F;  // beyond U+10FFFF above
    } else
        return {1, false};
    for (size_t k = 1; k < n; ++k) {
        if (i + k >= s.size()) return {k, false};
        const unsigned char b = static_cast<unsigned char>(s[i + k]);
        if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return {k, false};
    }
    return {n, true};
}

}  // namespace

std::string json_escape(const std::string &s) {
    std::string o = "\"";
    for (size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c == '"' || c == '\\') {
            o += '\\';
            o += char(c);
            ++i;
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
            ++i;
        } else {
            // Strings here are often file names, which on Linux are bytes, not always UTF-8,
            // while JSON text must be UTF-8. Valid UTF-8 passes unchanged; each ill-formed
            // subpart becomes U+FFFD, the replacement character (as Python's and browsers'
            // decoders do), so the output is always valid JSON. Lossy, on purpose: \u00XX per
            // byte would name a different, valid file (U+00FF is not the byte 0xFF), and
            // \udcXX (Python's surrogateescape) is a lone surrogate that strict parsers refuse.
            const Utf8Step step = utf8_step(s, i);
            if (step.valid) o.append(s, i, step.length);
            else o += "\\ufffd";
            i += step.length;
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
