// Comparing RGBA32F images: bit identity (what every accelerator must achieve against
// HSO_ACCEL_NONE) and the error of an image against a reference (RMSE, max abs, PSNR over all
// four premultiplied channels, with peak value 1).
#pragma once

#include <cstdint>
#include <vector>

namespace hso_bench {

struct ImageError {
    double rmse, max_abs, psnr;   // psnr = 10 log10(1 / mse); +inf for identical images
};

ImageError image_error(const std::vector<float> &image, const std::vector<float> &reference);

// Number of floats whose bits differ (0 = bit-identical; sizes must match, else all differ).
uint64_t differing_floats(const std::vector<float> &a, const std::vector<float> &b);

}  // namespace hso_bench
