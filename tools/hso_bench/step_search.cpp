// See step_search.h.
#include "step_search.h"

#include <algorithm>
#include <cmath>

namespace hso_bench {

double coarsest_step_reaching(const std::vector<double> &steps, const std::vector<double> &rmse, double target,
                              const std::function<double(double)> &rmse_at) {
    std::vector<size_t> order(steps.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return steps[a] > steps[b]; });
    for (size_t k = 0; k < order.size(); ++k) {
        if (rmse[order[k]] > target) continue;
        if (k == 0) return steps[order[0]];
        double fine = steps[order[k]], coarse = steps[order[k - 1]];
        for (int i = 0; i < 6; ++i) {
            const double mid = std::sqrt(fine * coarse);
            (rmse_at(mid) <= target ? fine : coarse) = mid;
        }
        return fine;
    }
    return 0;
}

}  // namespace hso_bench
