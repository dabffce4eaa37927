// The kernels' RowRays: make_ray's body (setup/camera.h, make_rays) on the level's double lanes, so a
// SIMD level's rays (and their bounds, ray_bounds.h) are make_ray's bit for bit.
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "base/ray.h"
#include "setup/camera.h"
#include "setup/render_setup.h"

namespace hso {

// The kernel's RowRays (kernel.h): make_rays over a row of up to a tile's pixels, bounded where the
// render has ray bounds. The scalar level calls make_ray, the one baseline copy of the body at W = 1.
template <class L>
void row_rays(const PreparedRender &pr, uint32_t x0, uint32_t n, uint32_t y, Ray *out) {
    const RayBounds *bounds = pr.bounds.active ? &pr.bounds : nullptr;
    if constexpr (L::W > 1) {
        // Every group's set-up, then every group's stores (RayLanes).
        using DL = typename L::DLanes;
        constexpr uint32_t w = uint32_t(DL::W);
        const auto group = [&](uint32_t i) { return n - i < w ? n - i : w; };  // rays from pixel x0 + i
        RayLanes<DL::W> lanes[kTileSize / w];
        for (uint32_t i = 0; i < n; i += w)
            set_up_rays<DL>(pr.camera, pr.space, x0 + i, group(i), y, pr.setup.step, pr.options.jitter, bounds,
                            lanes[i / w]);
        for (uint32_t i = 0; i < n; i += w) store_rays(lanes[i / w], x0 + i, group(i), y, pr.camera.width, out + i);
        return;
    }
    for (uint32_t i = 0; i < n; ++i) make_ray(pr.camera, pr.space, x0 + i, y, pr.setup.step, pr.options.jitter, bounds, out + i);
}

}  // namespace hso
