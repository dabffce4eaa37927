// Histogram summaries of a volume: what the benchmark's transfer functions were chosen from
// (`hso-bench --histogram` prints them, so the choice can be rechecked).
#pragma once

#include <string>

#include "common/core/volume.h"

namespace hso_bench {

// Value range, percentiles, a 32-bin text histogram (log scale) with the fraction of voxels at
// or above each bin, and the valley between the background peak and the next peak of the
// smoothed histogram (a natural place for the transparent-to-visible threshold).
std::string histogram_summary(const hso_tools::VolumeFile &volume);

}  // namespace hso_bench
