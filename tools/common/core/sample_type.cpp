#include "common/core/sample_type.h"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace hso_tools {

size_t sample_bytes(SampleType type) {
    switch (type) {
        case SampleType::UInt8:
        case SampleType::Int8: return 1;
        case SampleType::UInt16:
        case SampleType::Int16: return 2;
        case SampleType::UInt32:
        case SampleType::Int32:
        case SampleType::Float32: return 4;
        case SampleType::Float64: return 8;
    }
    return 1;
}

const char *sample_type_name(SampleType type) {
    switch (type) {
        case SampleType::UInt8: return "uint8";
        case SampleType::Int8: return "int8";
        case SampleType::UInt16: return "uint16";
        case SampleType::Int16: return "int16";
        case SampleType::UInt32: return "uint32";
        case SampleType::Int32: return "int32";
        case SampleType::Float32: return "float32";
        case SampleType::Float64: return "float64";
    }
    return "?";
}

bool host_is_big_endian() {
    const uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 0;
}

// One sample as a double, in the host's byte order after swapping if the file's differs.
static double decode(const unsigned char *p, SampleType type, bool swap) {
    unsigned char b[8];
    const size_t n = sample_bytes(type);
    for (size_t i = 0; i < n; ++i) b[i] = swap ? p[n - 1 - i] : p[i];
    switch (type) {
        case SampleType::UInt8: return b[0];
        case SampleType::Int8: return double(int8_t(b[0]));
        case SampleType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
        case SampleType::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
        case SampleType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
        case SampleType::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
        case SampleType::Float32: { float v; std::memcpy(&v, b, 4); return double(v); }
        case SampleType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
}

// Float data stays float: float32 samples are held as they are (NaN and inf included; the
// engine defines them), float64 ones rounded to the nearest float32. A finite value beyond the
// float32 range is refused rather than turned into an infinity.
static bool store_float_samples(const unsigned char *bytes, uint64_t count, SampleType type, bool swap,
                                const LinearMap &map, VolumeFile *v, std::string *why) {
    const size_t step = sample_bytes(type);
    std::vector<uint16_t> storage(size_t(count * 2), 0);
    unsigned char *out = reinterpret_cast<unsigned char *>(storage.data());
    for (uint64_t i = 0; i < count; ++i) {
        const double stored = decode(bytes + i * step, type, swap);
        const double x = map.identity() ? stored : map.slope * stored + map.intercept;
        if (std::isfinite(x) && std::fabs(x) > double(FLT_MAX)) {
            *why = "value " + std::to_string(x) + " at voxel " + std::to_string(i) + " is beyond the float32 range";
            return false;
        }
        const float f = float(x);
        std::memcpy(out + 4 * i, &f, 4);
    }
    v->type = HSO_VOXEL_FLOAT32;
    v->storage = std::move(storage);
    return true;
}

bool store_samples(const unsigned char *bytes, uint64_t count, SampleType type, bool big_endian,
                   const LinearMap &map, VolumeFile *v, std::string *why) {
    const bool swap = sample_bytes(type) > 1 && big_endian != host_is_big_endian();
    const size_t step = sample_bytes(type);
    if (type == SampleType::Float32 || type == SampleType::Float64)
        return store_float_samples(bytes, count, type, swap, map, v, why);
    // First pass: every value must be a whole number; find the range to pick the engine type.
    double lo = 0.0, hi = 0.0;
    for (uint64_t i = 0; i < count; ++i) {
        const double x = map.slope * decode(bytes + i * step, type, swap) + map.intercept;
        if (!(x == std::floor(x))) {  // also false for NaN and infinities
            *why = "value " + std::to_string(x) + " at voxel " + std::to_string(i) + " is not a whole number";
            return false;
        }
        if (i == 0 || x < lo) lo = x;
        if (i == 0 || x > hi) hi = x;
    }
    hso_voxel_type target;
    if ((type == SampleType::UInt8 || type == SampleType::Int8) && lo >= 0 && hi <= 255) target = HSO_VOXEL_UINT8;
    else if (lo >= -32768 && hi <= 32767 && (lo < 0 || type == SampleType::Int8 || type == SampleType::Int16 ||
                                             type == SampleType::Int32 || !map.identity()))
        target = HSO_VOXEL_INT16;  // signed data stays signed, so a CT transfer function keeps its HU
    else if (lo >= 0 && hi <= 65535) target = HSO_VOXEL_UINT16;
    else if (lo >= -32768 && hi <= 32767) target = HSO_VOXEL_INT16;
    else {
        *why = "values span " + std::to_string(lo) + " .. " + std::to_string(hi) +
               ", beyond what 16 bits hold (integer data is held as uint8, uint16 or int16)";
        return false;
    }
    v->type = target;
    const size_t out_bytes = target == HSO_VOXEL_UINT8 ? 1 : 2;
    v->storage.assign(size_t((count * out_bytes + 1) / 2), 0);
    unsigned char *out = reinterpret_cast<unsigned char *>(v->storage.data());
    for (uint64_t i = 0; i < count; ++i) {
        const double x = map.slope * decode(bytes + i * step, type, swap) + map.intercept;
        if (target == HSO_VOXEL_UINT8) out[i] = uint8_t(x);
        else if (target == HSO_VOXEL_UINT16) { const uint16_t s = uint16_t(x); std::memcpy(out + 2 * i, &s, 2); }
        else { const int16_t s = int16_t(x); std::memcpy(out + 2 * i, &s, 2); }
    }
    return true;
}

}  // namespace hso_tools
