// Small statistics over timings and ratios: medians for noisy timings, geometric means for
// ratios (the mean that treats 2x faster and 2x slower symmetrically).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hso_bench {

inline double median_of(std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double min_of(const std::vector<double> &v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::min_element(v.begin(), v.end());
}

inline double max_of(const std::vector<double> &v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(v.begin(), v.end());
}

// Geometric mean of positive values; NaN for an empty list.
inline double geomean_of(const std::vector<double> &v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    double s = 0;
    for (double x : v) s += std::log(x);
    return std::exp(s / double(v.size()));
}

}  // namespace hso_bench
