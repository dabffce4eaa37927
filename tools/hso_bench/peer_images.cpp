#include "peer_images.h"

#include <algorithm>
#include <cmath>

#include "common/oiio/image_file.h"

namespace hso_bench {
namespace {

uint8_t to_byte(float v) { return uint8_t(std::lround(255.0 * std::clamp(double(v), 0.0, 1.0))); }

}  // namespace

std::vector<float> quantised(const std::vector<float> &image) {
    std::vector<float> q(image.size());
    for (size_t i = 0; i < image.size(); ++i) q[i] = float(to_byte(image[i])) / 255.0f;
    return q;
}

void write_side_by_side(const std::string &path, const std::vector<float> &a, const std::vector<float> &b,
                        uint32_t size) {
    const uint32_t w = 3 * size;
    std::vector<uint8_t> rgb(size_t(w) * size * 3);
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x) {
            const size_t p = (size_t(y) * size + x) * 4;
            float d = 0;
            for (int c = 0; c < 4; ++c) d = std::max(d, std::fabs(a[p + c] - b[p + c]));
            for (int c = 0; c < 3; ++c) {
                rgb[(size_t(y) * w + x) * 3 + c] = to_byte(a[p + c]);
                rgb[(size_t(y) * w + size + x) * 3 + c] = to_byte(b[p + c]);
                rgb[(size_t(y) * w + 2 * size + x) * 3 + c] = to_byte(10 * d);
            }
        }
    hso_tools::write_image(path, w, size, rgb.data(), false, 3);
}

}  // namespace hso_bench
