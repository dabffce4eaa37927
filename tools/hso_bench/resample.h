// Resampling a volume to `factor` times its linear resolution (trilinear, rounded to the
// voxel type), with spacing divided by factor so the volume keeps its world size and a scene's
// camera sees the same object: the cost growth of one scene with resolution.
#pragma once

#include <cstdint>

#include "common/core/volume.h"

namespace hso_bench {

// New voxel i sits at old index (i + 0.5) / factor - 0.5 per axis (the voxel centres of the
// finer grid inside the same box), clamped to the old grid. factor 1 returns a copy.
hso_tools::VolumeFile upsample(const hso_tools::VolumeFile &volume, uint32_t factor);

}  // namespace hso_bench
