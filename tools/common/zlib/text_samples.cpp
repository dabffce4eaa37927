#include "common/zlib/text_samples.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

// Writes `value` as one sample of `type` (host order); false if it does not fit.
bool encode(double value, SampleType type, unsigned char *out) {
    auto put = [&](auto v, double lo, double hi) {
        if (!(value >= lo && value <= hi) || value != std::floor(value)) return false;
        const decltype(v) s = decltype(v)(value);
        std::memcpy(out, &s, sizeof s);
        return true;
    };
    switch (type) {
        case SampleType::UInt8: return put(uint8_t(), 0, 255);
        case SampleType::Int8: return put(int8_t(), -128, 127);
        case SampleType::UInt16: return put(uint16_t(), 0, 65535);
        case SampleType::Int16: return put(int16_t(), -32768, 32767);
        case SampleType::UInt32: return put(uint32_t(), 0, 4294967295.0);
        case SampleType::Int32: return put(int32_t(), -2147483648.0, 2147483647.0);
        case SampleType::Float32: {
            const float f = float(value);
            std::memcpy(out, &f, 4);
            return true;
        }
        case SampleType::Float64: std::memcpy(out, &value, 8); return true;
    }
    return false;
}

}  // namespace

std::vector<unsigned char> read_text_samples(const PayloadRegion &region, uint64_t count, SampleType type) {
    const RegularFile in = open_regular_file(region.path);
    const uint64_t size = in.size;
    const uint64_t start = region.offset + region.skip;
    // Every number takes at least two characters (a digit and a separator), bar the last.
    if (start > size || (size - start + 1) / 2 < count)
        throw ToolError(region.path + ": too little text for " + std::to_string(count) + " voxel values");
    // The text is held whole while it is parsed, so it counts against the volume cap.
    check_volume_bytes(region.path, size - start);
    std::string text(size_t(size - start), '\0');
    std::FILE *f = in.file.get();
    const bool ok = fseeko(f, off_t(start), SEEK_SET) == 0 && std::fread(&text[0], 1, text.size(), f) == text.size();
    if (!ok) throw ToolError(region.path + ": read error");
    std::vector<unsigned char> out(static_cast<size_t>(count * sample_bytes(type)));
    size_t pos = 0;
    for (uint64_t i = 0; i < count; ++i) {
        while (pos < text.size() && (std::isspace(static_cast<unsigned char>(text[pos])) || text[pos] == ',')) ++pos;
        const size_t end = text.find_first_of(" \t\r\n\v\f,", pos);
        const std::string word = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos = end == std::string::npos ? text.size() : end;
        if (word.empty())
            throw ToolError(region.path + ": the text data ends after " + std::to_string(i) + " of " +
                            std::to_string(count) + " values");
        double value;
        if (!parse_finite(word, &value) || !encode(value, type, out.data() + i * sample_bytes(type)))
            throw ToolError(region.path + ": text value '" + word + "' is not a " + sample_type_name(type));
    }
    return out;
}

uint64_t skip_lines(const std::string &path, uint64_t offset, uint64_t lines) {
    const RegularFile in = open_regular_file(path);
    std::FILE *f = in.file.get();
    uint64_t at = offset, seen = 0;
    if (fseeko(f, off_t(offset), SEEK_SET) == 0) {
        for (int c; seen < lines && (c = std::fgetc(f)) != EOF; ++at)
            if (c == '\n') ++seen;
    }
    if (seen < lines) throw ToolError(path + ": the file ends before the " + std::to_string(lines) + " lines to skip");
    return at;
}

}  // namespace hso_tools
