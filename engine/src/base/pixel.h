// The last step of a ray: its colour over the background, stored as RGBA32F or RGBA8.
#pragma once

#include <cstdint>
#include <cstring>

#include "base/compiler.h"

namespace hso {

HSO_INLINE uint8_t to_unorm8(float v) {
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
    return uint8_t(v * 255.0f + 0.5f);
}

HSO_INLINE void store_pixel(const float rgba[4], const float background[4], bool float_pixels,
                            unsigned char *px) {
    const float behind = 1.0f - rgba[3];
    float out[4];
    for (int c = 0; c < 4; ++c) out[c] = rgba[c] + behind * background[c];
    if (float_pixels) {
        std::memcpy(px, out, sizeof out);
    } else {
        for (int c = 0; c < 4; ++c) px[c] = to_unorm8(out[c]);
    }
}

}  // namespace hso
