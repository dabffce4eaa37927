// The coarsest step at which hso's image error comes down to a peer's (the peers' headlines:
// hso's time to a peer's error is its time at that step).
#pragma once

#include <functional>
#include <vector>

namespace hso_bench {

// The coarsest step whose error is at most `target`, given the errors `rmse` measured at `steps`
// (any order) and `rmse_at` to score another step: the measured steps bracket it (the coarsest one
// at or under the target and the next coarser one above it), then the bracket is halved in
// log(step) six times, each midpoint rendered and scored (a bracket of one octave ends within
// 1.1% of the crossing). The step returned was scored and meets the target. Returns 0 if no
// measured step meets it; the coarsest measured step if that one already does.
double coarsest_step_reaching(const std::vector<double> &steps, const std::vector<double> &rmse, double target,
                              const std::function<double(double)> &rmse_at);

}  // namespace hso_bench
