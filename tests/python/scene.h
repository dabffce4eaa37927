// The scene the Python binding test renders on both sides. Python reads the voxels and the
// table from the files python_reference writes; the camera and settings below are spelled out
// again in test_binding.py. Keep the two in step: a mismatch fails the bit-for-bit
// comparison, it cannot pass silently.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "hso/hso.h"

namespace reference_scene {

constexpr uint32_t kDims[3] = {23, 19, 17};  // odd sizes: no power-of-two shortcuts
constexpr uint32_t kWidth = 40, kHeight = 30;

// int16 voxels: a signed blob with a negative background, so the int16 path is exercised.
inline std::vector<uint16_t> volume() {
    std::vector<uint16_t> v;
    for (uint32_t z = 0; z < kDims[2]; ++z)
        for (uint32_t y = 0; y < kDims[1]; ++y)
            for (uint32_t x = 0; x < kDims[0]; ++x) {
                const int dx = int(x) - 11, dy = int(y) - 9, dz = int(z) - 8;
                const int r2 = dx * dx + 2 * dy * dy + 3 * dz * dz;
                v.push_back(uint16_t(int16_t(r2 < 90 ? 900 - 9 * r2 + int(x * y) % 37 : -500)));
            }
    return v;
}

// 64 entries over [-100, 900]: transparent low end, then colour and opacity rising.
inline std::vector<float> transfer_function() {
    std::vector<float> t;
    for (int i = 0; i < 64; ++i) {
        const float f = float(i) / 63.0f;
        t.insert(t.end(), {f, 0.5f * f, 1.0f - f, i < 10 ? 0.0f : 0.4f * f});
    }
    return t;
}

inline hso_engine_desc engine_desc(const void *voxels) {
    hso_engine_desc d{};
    d.volume.voxels = voxels;
    d.volume.type = HSO_VOXEL_INT16;
    for (int a = 0; a < 3; ++a) d.volume.dims[a] = kDims[a];
    d.volume.spacing[0] = 1.0f;
    d.volume.spacing[1] = 1.25f;
    d.volume.spacing[2] = 1.5f;
    d.worker_count = 2;
    return d;
}

inline hso_transfer_function_desc tf_desc(const float *rgba) {
    hso_transfer_function_desc d{};
    d.rgba = rgba;
    d.entry_count = 64;
    d.window_lo = -100.0f;
    d.window_hi = 900.0f;
    return d;
}

inline hso_render_desc render_desc() {
    hso_render_desc rd{};
    rd.camera.projection = HSO_PROJECTION_PERSPECTIVE;
    const float position[3] = {40.0f, -30.0f, 35.0f}, target[3] = {11.0f, 11.25f, 12.0f}, up[3] = {0, 0, 1};
    for (int a = 0; a < 3; ++a) {
        rd.camera.position[a] = position[a];
        rd.camera.target[a] = target[a];
        rd.camera.up[a] = up[a];
    }
    rd.camera.fov_y_degrees = 35.0f;
    rd.step = 0.375f;
    rd.termination_opacity = 0.95f;
    rd.background[3] = 1.0f;
    rd.background[2] = 0.25f;
    rd.shading = HSO_SHADING_PHONG;
    rd.accelerator = HSO_ACCEL_HALF_SKEWED;
    return rd;
}

}  // namespace reference_scene
