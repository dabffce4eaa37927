#include "common/core/volume_statistics.h"

#include <cmath>
#include <cstring>

namespace hso_tools {

static VolumeStatistics float_statistics(const VolumeFile &v) {
    VolumeStatistics s;
    s.is_float = true;
    const uint64_t n = v.voxel_count();
    const unsigned char *bytes = reinterpret_cast<const unsigned char *>(v.voxels());
    double sum = 0.0;
    uint64_t finite = 0;
    for (uint64_t i = 0; i < n; ++i) {
        float x;
        std::memcpy(&x, bytes + 4 * i, 4);
        if (std::isnan(x)) { ++s.nan; continue; }
        if (std::isinf(x)) { ++s.infinite; continue; }
        if (finite == 0 || x < s.float_min) s.float_min = x;
        if (finite == 0 || x > s.float_max) s.float_max = x;
        ++finite;
        sum += double(x);
        s.zero += x == 0.0f;
    }
    s.mean = finite ? sum / double(finite) : 0.0;
    return s;
}

VolumeStatistics volume_statistics(const VolumeFile &v, uint32_t bin_count) {
    if (v.type == HSO_VOXEL_FLOAT32) return float_statistics(v);
    // counts[value - base] for every value the type can hold.
    const int32_t base = v.type == HSO_VOXEL_INT16 ? -32768 : 0;
    std::vector<uint64_t> counts(v.type == HSO_VOXEL_UINT8 ? 256 : 65536, 0);
    const uint64_t n = v.voxel_count();
    const unsigned char *bytes = reinterpret_cast<const unsigned char *>(v.voxels());
    for (uint64_t i = 0; i < n; ++i) {
        if (v.type == HSO_VOXEL_UINT8) ++counts[bytes[i]];
        else if (v.type == HSO_VOXEL_UINT16) ++counts[v.storage[i]];
        else ++counts[size_t(int32_t(int16_t(v.storage[i])) - base)];
    }
    VolumeStatistics s;
    bool seen = false;
    double sum = 0.0;
    for (size_t k = 0; k < counts.size(); ++k) {
        if (!counts[k]) continue;
        const int32_t value = int32_t(k) + base;
        if (!seen) s.min = value;
        seen = true;
        s.max = value;
        sum += double(value) * double(counts[k]);
    }
    s.mean = n ? sum / double(n) : 0.0;
    s.zero = counts[size_t(-base)];
    // The p-th percentile: the smallest value with at least p% of the voxels at or below it.
    const double wanted[5] = {0.01, 0.10, 0.50, 0.90, 0.99};
    int32_t *out[5] = {&s.p1, &s.p10, &s.p50, &s.p90, &s.p99};
    uint64_t below = 0;
    int next = 0;
    for (size_t k = 0; k < counts.size() && next < 5; ++k) {
        below += counts[k];
        while (next < 5 && double(below) >= wanted[next] * double(n)) *out[next++] = int32_t(k) + base;
    }
    const int64_t span = int64_t(s.max) - s.min + 1;
    const int64_t bins = span < int64_t(bin_count) ? span : int64_t(bin_count);
    for (int64_t b = 0; b < bins; ++b) {
        HistogramBin bin{int32_t(s.min + span * b / bins), int32_t(s.min + span * (b + 1) / bins - 1), 0};
        for (int64_t value = bin.lo; value <= bin.hi; ++value) bin.count += counts[size_t(value - base)];
        s.bins.push_back(bin);
    }
    return s;
}

}  // namespace hso_tools
