// The knobs section's one piece of arithmetic: on a front of plain renders (step, RMSE, time),
// the step at which RMSE reaches a target, interpolated log-linearly between the two measured
// steps around it (log RMSE and log time linear in log step), and the time there.
#pragma once

#include <vector>

namespace hso_bench {

struct FrontPoint {
    double step, rmse, ms;
};

struct StepMatch {
    enum Kind {
        Interpolated,      // between two measured steps: step and ms are interpolated
        AtCoarsest,        // the coarsest measured step is already at or below the target
        BeyondFinest,      // not reached even at the finest measured step (no extrapolation)
        NoData,            // fewer than one usable point
    } kind;
    double step, ms;       // Interpolated: the estimate; AtCoarsest / BeyondFinest: that point's
};

// points in any order; points with non-positive step, RMSE or time are left out. The first
// crossing from the coarse end wins if the front is not monotonic.
StepMatch plain_step_reaching(std::vector<FrontPoint> points, double target_rmse);

}  // namespace hso_bench
