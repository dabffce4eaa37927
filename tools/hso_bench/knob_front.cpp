#include "knob_front.h"

#include <algorithm>
#include <cmath>

namespace hso_bench {

StepMatch plain_step_reaching(std::vector<FrontPoint> points, double target_rmse) {
    points.erase(std::remove_if(points.begin(), points.end(),
                                [](const FrontPoint &p) { return !(p.step > 0 && p.rmse > 0 && p.ms > 0); }),
                 points.end());
    if (points.empty() || !(target_rmse > 0)) return StepMatch{StepMatch::NoData, NAN, NAN};
    std::sort(points.begin(), points.end(), [](const FrontPoint &a, const FrontPoint &b) { return a.step > b.step; });
    if (points.front().rmse <= target_rmse) return StepMatch{StepMatch::AtCoarsest, points.front().step, points.front().ms};
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        const FrontPoint &a = points[i], &b = points[i + 1];   // a coarser, a.rmse > target
        if (b.rmse > target_rmse) continue;
        const double t = (std::log(target_rmse) - std::log(a.rmse)) / (std::log(b.rmse) - std::log(a.rmse));
        const double log_step = std::log(a.step) + t * (std::log(b.step) - std::log(a.step));
        const double log_ms = std::log(a.ms) + t * (std::log(b.ms) - std::log(a.ms));
        return StepMatch{StepMatch::Interpolated, std::exp(log_step), std::exp(log_ms)};
    }
    return StepMatch{StepMatch::BeyondFinest, points.back().step, points.back().ms};
}

}  // namespace hso_bench
