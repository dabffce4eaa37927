// A run: consecutive lattice points [begin, end) of one ray that a traversal hands the sampler.
// Every traversal (traverse_*.h) is a source of runs with one call,
//
//     bool next(Run &run, WorkerCounters &counters);   // false: the ray has no more runs
//
// yielding runs in ray order; integrate_run() (integrate.h) samples them and alone decides
// early termination. Consecutive visible leaves merge into one run until it holds kRunPoints
// points, so the sampler gets long runs to fill its lanes with, while the traversal never looks
// more than that far past a point where the ray may terminate.
#pragma once

#include <cstdint>

#include "hso/hso.h"

namespace hso {

struct Run {
    int64_t begin, end;   // begin < end
};

// The length at which a traversal stops merging visible leaves into the run it is building
// (HSO_RUN_POINTS). A constant, not the SIMD width: counters must not depend on the level.
constexpr int64_t kRunPoints = HSO_RUN_POINTS;

}  // namespace hso
