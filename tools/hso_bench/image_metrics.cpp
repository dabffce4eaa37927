#include "image_metrics.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace hso_bench {

ImageError image_error(const std::vector<float> &image, const std::vector<float> &reference) {
    ImageError e{0, 0, std::numeric_limits<double>::infinity()};
    if (image.size() != reference.size() || image.empty()) {
        e.rmse = e.max_abs = std::numeric_limits<double>::quiet_NaN();
        e.psnr = e.rmse;
        return e;
    }
    double sum = 0;
    for (size_t i = 0; i < image.size(); ++i) {
        const double d = double(image[i]) - double(reference[i]);
        sum += d * d;
        e.max_abs = std::fabs(d) > e.max_abs ? std::fabs(d) : e.max_abs;
    }
    const double mse = sum / double(image.size());
    e.rmse = std::sqrt(mse);
    if (mse > 0) e.psnr = 10.0 * std::log10(1.0 / mse);
    return e;
}

uint64_t differing_floats(const std::vector<float> &a, const std::vector<float> &b) {
    if (a.size() != b.size()) return a.size() > b.size() ? a.size() : b.size();
    uint64_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
    return n;
}

}  // namespace hso_bench
