// Runs of up to 16 rays, one per lane, for the integrator across rays (integrate_batch.h): the
// traversal across rays (lane_rays.h) parks each lane whose run is complete and, once enough
// lanes wait, hands their runs over together. Lane j samples the points k[j] .. end[j] - 1 of its
// own ray, composited into its rgba; where that ray terminates, stop[j] is the terminating point.
#pragma once

#include <cstdint>

namespace hso {

struct RayBatch {
    static constexpr int kLanes = 16;   // the widest lane type's W
    alignas(64) int32_t k[kLanes], end[kLanes], stop[kLanes];
    alignas(64) float entry[3][kLanes], dir[3][kLanes], view[3][kLanes];   // the lanes' rays (Ray)
    alignas(64) float rgba[4][kLanes];                                     // their RayAccum::rgba
    uint32_t lanes;                                                         // bit j: lane j has a run
};

}  // namespace hso
