// make_ray (the scalar level's ray set-up, setup/camera.cpp) bounds each ray from the float entry
// and direction the Ray stores, as the SIMD levels' make_rays do, so every level's traversal
// starts and stops at the same lattice points and counts the same node visits. Checked against
// bound_rays run here on the stored floats, for random perspective and orthographic cameras and
// random per-block depths. (GCC 12 at -O3 once dropped the float rounding of two axes inside
// make_ray: 22 of these 2.4 million rays came out bounded from their unrounded doubles.)
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "base/lanes_scalar.h"
#include "setup/camera.h"
#include "setup/ray_bounds.h"

namespace {

hso::VolumeConfig volume_config(uint32_t x, uint32_t y, uint32_t z) {
    hso::VolumeConfig v{};
    const uint32_t dims[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
        v.dims[a] = v.global_dims[a] = v.owned_end[a] = dims[a];
        v.spacing[a] = 1.0f;
        v.direction[a][a] = 1.0;
    }
    return v;
}

}  // namespace

TEST_CASE("make_ray bounds its ray from the floats it stores, as the SIMD levels do") {
    const hso::RaySpace space = hso::make_ray_space(volume_config(200, 150, 90));
    const uint32_t width = 512, height = 384, block = 4;
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<float> near_depth(size_t(width / block) * (height / block)), far_depth(near_depth.size());
    uint64_t rays = 0, bounded = 0, wrong = 0;
    for (int camera = 0; camera < 40; ++camera) {
        CAPTURE(camera);
        const bool ortho = camera % 2 == 1;
        const double azimuth = unit(rng) * 6.2831853, elevation = unit(rng) * 2.0 - 1.0, distance = 350.0 + 500.0 * unit(rng);
        hso_camera c{};
        c.projection = ortho ? HSO_PROJECTION_ORTHOGRAPHIC : HSO_PROJECTION_PERSPECTIVE;
        const double centre[3] = {99.5 + 10.0 * unit(rng), 74.5, 44.5};
        const double dir[3] = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                               std::sin(elevation)};
        for (int a = 0; a < 3; ++a) {
            c.target[a] = float(centre[a]);
            c.position[a] = float(centre[a] + distance * dir[a]);
        }
        hso::CameraFrame cam{};
        REQUIRE(hso::resolve_camera(c, space, width, height, &cam) == HSO_OK);
        // Depths near the volume's, so the bounds' floors fall anywhere; some blocks with none.
        for (size_t b = 0; b < near_depth.size(); ++b) {
            const bool none = unit(rng) < 0.1;
            near_depth[b] = none ? INFINITY : float(distance - 150.0 + 200.0 * unit(rng));
            far_depth[b] = none ? -INFINITY : near_depth[b] + float(300.0 * unit(rng));
        }
        hso::RayBounds bounds{};
        bounds.active = true;
        bounds.orthographic = ortho;
        bounds.level = 3;
        bounds.block = block;
        bounds.columns = width / block;
        bounds.rows = height / block;
        for (int a = 0; a < 3; ++a) {
            bounds.eye[a] = cam.eye[a];
            bounds.axis[a] = cam.forward[a];
        }
        bounds.base = ortho ? 0.0 : 1.0;
        bounds.near_depth = near_depth.data();
        bounds.far_depth = far_depth.data();
        const double step = camera % 3 == 0 ? 0.0625 : (camera % 3 == 1 ? 0.5 : 2.5);
        for (uint32_t y = 0; y < height; ++y)
            for (uint32_t x = 0; x < width; ++x) {
                hso::Ray ray{};
                hso::make_ray(cam, space, x, y, step, camera % 4 < 2, &bounds, &ray);
                if (ray.count == 0) continue;
                ++rays;
                using DL = hso::scalar::DLanes;
                DL::D entry[3], direction[3];
                for (int a = 0; a < 3; ++a) {
                    entry[a] = DL::set(double(ray.entry[a]));
                    direction[a] = DL::set(double(ray.dir[a]));
                }
                const DL::D points = DL::set(double(ray.count));
                DL::D first = DL::set(0.0), end = points;
                hso::bound_rays<DL>(bounds, x, 1, y, step, entry, direction, points, &first, &end);
                bounded += ray.first > 0 || ray.end < ray.count;
                wrong += int64_t(first.v) != ray.first || int64_t(end.v) != ray.end;
            }
    }
    MESSAGE(rays << " rays, " << bounded << " narrowed by the bounds, " << wrong << " bounded otherwise");
    CHECK(rays > 1000000);
    CHECK(bounded > rays / 2);
    CHECK(wrong == 0);
}
