// What hso-info reports about a volume's values: range, mean, the share of voxels at zero,
// percentiles and a coarse histogram. Computed exactly from a count per possible value (the
// integer voxel types are at most 16 bits wide). float32 volumes get the finite values' range
// and mean and the NaN and infinity counts only (is_float; no percentiles or histogram).
#pragma once

#include <cstdint>
#include <vector>

#include "common/core/volume.h"

namespace hso_tools {

struct HistogramBin {
    int32_t lo, hi;      // values lo .. hi inclusive
    uint64_t count;
};

struct VolumeStatistics {
    int32_t min = 0, max = 0;
    double mean = 0.0;
    uint64_t zero = 0;               // voxels exactly 0
    int32_t p1 = 0, p10 = 0, p50 = 0, p90 = 0, p99 = 0;
    std::vector<HistogramBin> bins;  // `bin_count` equal bins over min .. max (fewer if narrow)
    bool is_float = false;           // float32: the fields below instead of min .. bins
    double float_min = 0.0, float_max = 0.0;  // finite voxels (0, 0 when there is none)
    uint64_t nan = 0, infinite = 0;
};

VolumeStatistics volume_statistics(const VolumeFile &v, uint32_t bin_count = 16);

}  // namespace hso_tools
