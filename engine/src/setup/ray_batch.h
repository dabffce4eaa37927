// Runs of up to 16 rays, one per lane, for the integrator across rays (integrate_batch.h): the
// traversal across rays (lane_rays.h) hands over each ray whose run is complete and, once W
// wait, their runs are sampled together. Lane j samples the points k[j] .. end[j] - 1 of its own
// ray, composited into its rgba; where that ray terminates, stop[j] is the terminating point.
// Runs differ in length, so a batch stops once fewer than min_lanes lanes are still sampling:
// k[j] then says how far lane j got, and its run goes on in a later batch beside new ones.
//
// Pre-integration (integrate_batch_segments.h) uses the same slots for the points of a run's
// segments: lane j samples points k[j] .. end[j] - 1, each the back of the segment from the point
// before it, whose scalar lane j keeps in front[j] (bit j of `fronted` set) from one point, and
// one batch, to the next; stop[j] is then the front point of the terminating segment.
#pragma once

#include <cstdint>

namespace hso {

struct RayBatch {
    static constexpr int kLanes = 16;   // the widest lane type's W
    alignas(64) int32_t k[kLanes], end[kLanes], stop[kLanes];
    alignas(64) float entry[3][kLanes], dir[3][kLanes], view[3][kLanes];   // the lanes' rays (Ray)
    alignas(64) float rgba[4][kLanes];                                     // their RayAccum::rgba
    alignas(64) float front[kLanes];  // pre-integration: the scalar at point k[j] - 1
    uint32_t lanes;                                                         // bit j: lane j has a run
    uint32_t min_lanes;   // stop once fewer lanes than this are sampling (0: sample every run out)
    uint32_t done;        // out: lanes whose run is done (sampled out, or its ray terminated)
    uint32_t terminated;  // out: lanes whose ray terminated (stop[j] is valid)
    uint32_t fronted;     // in and out, pre-integration: lanes whose front[j] is set
};

}  // namespace hso
