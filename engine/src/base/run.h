// A run: consecutive lattice points [begin, end) of one ray that a traversal hands the sampler.
// Every traversal (traverse_*.h) is a source of runs with one call,
//
//     bool next(Run &run, WorkerCounters &counters);   // false: the ray has no more runs
//
// yielding runs in ray order; integrate_run() (integrate.h) samples them and alone decides
// early termination. Consecutive visible leaves merge into one run until it holds kRunPoints
// points (a ray's first run) or up to kLongRunPoints (later ones), so the sampler gets long runs
// to fill its lanes with, while the traversal never looks more than that far past a point where
// the ray may terminate. Most rays that terminate on an opaque surface do so in their first run;
// a ray that went on with some opacity is crossing translucent matter, where each run's hand-over
// to the sampler costs more than looking further ahead (docs/DESIGN.md, "Longer runs after a
// ray's first").
#pragma once

#include <cstdint>

#include "hso/hso.h"

namespace hso {

struct Run {
    int64_t begin, end;   // begin < end
};

// The lengths at which a traversal stops merging visible leaves into the run it is building
// (HSO_RUN_POINTS, HSO_LONG_RUN_POINTS): constants, not the SIMD width, since counters must not
// depend on the level. The same rule in every traversal, scalar and across rays.
constexpr int64_t kRunPoints = HSO_RUN_POINTS;
constexpr int64_t kLongRunPoints = HSO_LONG_RUN_POINTS;

// The length of a ray's run after its first, from the opacity the ray has composited so far:
// long once it is above 0. A ray still at 0 has seen only transparent samples, and on an opaque
// surface it would terminate within a few points of the next run's start.
constexpr int64_t later_run_points(float opacity) { return opacity > 0.0f ? kLongRunPoints : kRunPoints; }

}  // namespace hso
