// Maximum and minimum intensity projections (hso_render_desc.mode) against what they mean: the
// largest and smallest sample of each ray, through the transfer function as given; the octrees
// skipping what cannot beat a ray's extreme and rays stopping at the end of their range, seen in
// the counters; and the errors. Accelerator and SIMD-level identity with projections is in
// accel_identity_test.cpp and simd_levels_test.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

constexpr uint32_t kNx = 16, kNy = 12, kNz = 20;

// An orthographic view along +z with one pixel per voxel column: pixel (i, j) looks down column
// x = kNx - 1 - i (the camera's right is -x), y = kNy - 1 - j, exactly through voxel centres, so
// a sample at z blends only voxels (x, y, floor(z)) and (x, y, floor(z) + 1). The rays enter at
// z = -0.5, so at step 1 the lattice is z = -0.5, 0.5, ..., kNz - 0.5.
hso_render_desc down_the_columns() {
    hso_render_desc rd{};
    const double eye[3] = {kNx / 2.0 - 0.5, kNy / 2.0 - 0.5, -50.0}, target[3] = {eye[0], eye[1], 10.0},
                 up[3] = {0.0, 1.0, 0.0};
    rd.camera = look(true, eye, target, up, double(kNy));
    rd.step = 1.0f;
    return rd;
}

// The samples of column (x, y) on that lattice: the edge voxels at the faces, midpoints between.
std::vector<double> column_samples(const Volume &v, uint32_t x, uint32_t y) {
    std::vector<double> s;
    s.push_back(v.get(x, y, 0));
    for (uint32_t z = 0; z + 1 < kNz; ++z) s.push_back(0.5 * (v.get(x, y, z) + v.get(x, y, z + 1)));
    s.push_back(v.get(x, y, kNz - 1));
    return s;
}

// Opaque grey ramp over [lo, hi]: a value's pixel is (f, f, f, 1) with f its place in the window.
Table grey(float lo, float hi) {
    Table t;
    t.lo = lo;
    t.hi = hi;
    t.rgba = {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    return t;
}

Volume noise_volume() {
    return make_volume(HSO_VOXEL_UINT16, kNx, kNy, kNz,
                       [](uint32_t x, uint32_t y, uint32_t z) { return int32_t(1000 + hash3(x, y, z, 5) % 50000); });
}

}  // namespace

TEST_CASE("MIP and MinIP are the largest and smallest sample of each ray, through the transfer function") {
    const Volume v = noise_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    const float lo = 5000.0f, hi = 45000.0f;  // a window inside the values: both clamps are used
    set_table(e, grey(lo, hi));
    for (hso_mode mode : {HSO_MODE_MIP, HSO_MODE_MINIP}) {
        CAPTURE(mode);
        for (hso_accelerator accel : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED}) {
            CAPTURE(accel);
            hso_render_desc rd = down_the_columns();
            rd.mode = mode;
            rd.accelerator = accel;
            hso_render_stats stats;
            const std::vector<float> img = render_f32(e, rd, kNx, kNy, &stats);
            CHECK(stats.rays_hit == kNx * kNy);
            double worst = 0.0;
            for (uint32_t j = 0; j < kNy; ++j)
                for (uint32_t i = 0; i < kNx; ++i) {
                    const std::vector<double> s = column_samples(v, kNx - 1 - i, kNy - 1 - j);
                    double x = mode == HSO_MODE_MIP ? *std::max_element(s.begin(), s.end())
                                                    : *std::min_element(s.begin(), s.end());
                    x = std::min(std::max(x, double(lo)), double(hi));
                    const double f = (x - lo) / (hi - lo);
                    const float *px = &img[4 * (j * kNx + i)];
                    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(px[c] - f));
                    CHECK(px[3] == 1.0f);
                }
            MESSAGE("largest difference from the column's extreme: " << worst);
            CHECK(worst < 1e-6);
        }
    }
}

TEST_CASE("MIP and MinIP: the octrees skip what cannot beat a ray's extreme, and rays stop at the end of the range") {
    // Zero background, a few bright blobs and one dim one.
    const Volume v = make_volume(HSO_VOXEL_UINT8, 64, 64, 64, [](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const int dx = int(x) - 20, dy = int(y) - 30, dz = int(z) - 40;
        if (dx * dx + dy * dy + dz * dz < 60) return 200;
        if (x > 40 && x < 50 && y > 10 && y < 20) return 120;
        return 0;
    });
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, grey(0.0f, 255.0f));
    hso_render_desc rd{};
    rd.camera = orbit(v, 30, 20, 1.5, false);
    rd.mode = HSO_MODE_MIP;
    rd.step = 0.5f;
    rd.accelerator = HSO_ACCEL_NONE;
    hso_render_stats none, octree, skewed;
    const std::vector<float> ref = render_f32(e, rd, 48, 48, &none);
    rd.accelerator = HSO_ACCEL_OCTREE;
    CHECK(same_bits(render_f32(e, rd, 48, 48, &octree), ref));
    rd.accelerator = HSO_ACCEL_HALF_SKEWED;
    CHECK(same_bits(render_f32(e, rd, 48, 48, &skewed), ref));
    MESSAGE("MIP samples: none " << none.samples << ", octree " << octree.samples << ", half-skewed " << skewed.samples);
    // A ray skips its zeros only after its first sample (the window starts at 0 = the
    // background), and then everything that cannot beat what it has found.
    CHECK(octree.samples * 4 < none.samples);
    CHECK(skewed.samples <= octree.samples);
    CHECK(octree.leaps > 0);
    // The clamp range ends at the voxels' largest value, 200: rays through the bright blob's
    // core stop there.
    CHECK(none.terminated > 0);
    CHECK(none.terminated < none.rays_hit);

    // MinIP over a window that starts above the background: every ray that meets a zero is done
    // at once (its extreme is the window's low end), and the octrees skip nothing they need.
    set_table(e, grey(50.0f, 255.0f));
    rd.mode = HSO_MODE_MINIP;
    rd.accelerator = HSO_ACCEL_NONE;
    const std::vector<float> minip = render_f32(e, rd, 48, 48, &none);
    CHECK(none.terminated == none.rays_hit);
    // Most rays enter through background and end at their first sample.
    CHECK(none.samples < 2 * none.rays_hit);
    // MIP with that window: the zeros lie below it, so the octrees skip them from the start.
    rd.mode = HSO_MODE_MIP;
    rd.accelerator = HSO_ACCEL_OCTREE;
    render_f32(e, rd, 48, 48, &octree);
    rd.accelerator = HSO_ACCEL_NONE;
    render_f32(e, rd, 48, 48, &none);
    MESSAGE("MIP above the background: none " << none.samples << ", octree " << octree.samples);
    CHECK(octree.samples * 10 < none.samples);
}

TEST_CASE("the default accelerator for a projection: the octree for sparse data, none for dense") {
    // Sparse: a ball in zeros, window from 0 (every ray skips the zeros from its first point).
    const Volume sparse = make_volume(HSO_VOXEL_UINT8, 64, 64, 64, [](uint32_t x, uint32_t y, uint32_t z) {
        const int dx = int(x) - 32, dy = int(y) - 30, dz = int(z) - 34;
        return dx * dx + dy * dy + dz * dz < 100 ? 220 : 0;
    });
    Engine s(engine_desc(sparse));
    REQUIRE(s.status() == HSO_OK);
    set_table(s, grey(0.0f, 255.0f));
    hso_render_desc rd{};
    rd.mode = HSO_MODE_MIP;
    hso_render_stats by_default, octree;
    const std::vector<float> a = render_f32(s, rd, 32, 32, &by_default);
    rd.accelerator = HSO_ACCEL_OCTREE;
    CHECK(same_bits(render_f32(s, rd, 32, 32, &octree), a));
    CHECK(by_default.node_visits == octree.node_visits);
    CHECK(by_default.node_visits > 0);
    // Dense: noise everywhere above the window's low end; the octree could skip nothing at first.
    const Volume dense = noise_volume();
    Engine d(engine_desc(dense));
    REQUIRE(d.status() == HSO_OK);
    set_table(d, grey(5000.0f, 45000.0f));
    for (hso_mode mode : {HSO_MODE_MIP, HSO_MODE_MINIP}) {
        CAPTURE(mode);
        hso_render_desc dd{};
        dd.mode = mode;
        hso_render_stats stats;
        const std::vector<float> img = render_f32(d, dd, 32, 32, &stats);
        CHECK(stats.node_visits == 0);
        CHECK(stats.samples == stats.lattice_points);
        dd.accelerator = HSO_ACCEL_NONE;
        CHECK(same_bits(render_f32(d, dd, 32, 32), img));
    }
}

TEST_CASE("MIP stops a ray at the voxels' largest value") {
    // The largest value fills the front slab the camera looks into: every ray ends at once.
    const Volume v = make_volume(HSO_VOXEL_INT16, 24, 24, 24, [](uint32_t x, uint32_t, uint32_t z) {
        return z < 3 ? 900 : int32_t(x * 10);
    });
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, grey(-100.0f, 2000.0f));  // the window reaches past the data: the clamp is 900
    hso_render_desc rd{};                  // the default camera looks along +z, at the z = 0 face
    rd.mode = HSO_MODE_MIP;
    hso_render_stats stats;
    const std::vector<float> img = render_f32(e, rd, 32, 32, &stats);
    CHECK(stats.rays_hit > 0);
    CHECK(stats.terminated == stats.rays_hit);
    CHECK(stats.samples == stats.rays_hit);
    const float expected = float((900.0 + 100.0) / 2100.0);
    const uint32_t centre = 16 * 32 + 16;
    CHECK(std::fabs(img[4 * centre] - expected) < 1e-6f);
}

TEST_CASE("projections: errors leave the image untouched") {
    const Volume v = noise_volume();
    hso_engine_desc d = engine_desc(v);
    d.preintegration = 1;
    Engine e(d);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, grey(0.0f, 60000.0f));
    std::vector<float> pixels(4 * 8 * 8, 7.0f);
    hso_image image{};
    image.pixels = pixels.data();
    image.width = image.height = 8;
    image.format = HSO_FORMAT_RGBA32F;
    struct Bad {
        const char *what;
        int32_t mode;  // the field's bits (a value outside the enum may not be held as one)
        hso_shading shading;
        uint32_t preintegrate;
        hso_status expected;
    };
    for (const Bad &b : {Bad{"mode 4", 4, HSO_SHADING_DEFAULT, 0, HSO_ERROR_INVALID_ENUM},
                         Bad{"mode -1", -1, HSO_SHADING_DEFAULT, 0, HSO_ERROR_INVALID_ENUM},
                         Bad{"mode FORCE_32", 0x7fffffff, HSO_SHADING_DEFAULT, 0, HSO_ERROR_INVALID_ENUM},
                         Bad{"MIP with Phong", HSO_MODE_MIP, HSO_SHADING_PHONG, 0, HSO_ERROR_INVALID_ARGUMENT},
                         Bad{"MinIP with Phong", HSO_MODE_MINIP, HSO_SHADING_PHONG, 0, HSO_ERROR_INVALID_ARGUMENT},
                         Bad{"MIP pre-integrated", HSO_MODE_MIP, HSO_SHADING_NONE, 1, HSO_ERROR_INVALID_ARGUMENT}}) {
        CAPTURE(b.what);
        hso_render_desc rd{};
        std::memcpy(&rd.mode, &b.mode, sizeof rd.mode);
        rd.shading = b.shading;
        rd.preintegrate = b.preintegrate;
        hso_render_stats stats;
        stats.samples = 99;
        CHECK(hso_render(e.get(), &rd, &image, &stats) == b.expected);
        CHECK(stats.samples == 0);
        CHECK(std::all_of(pixels.begin(), pixels.end(), [](float p) { return p == 7.0f; }));
    }
    hso_render_desc rd{};
    rd.mode = HSO_MODE_COMPOSITE;  // the explicit default works, with shading and pre-integration
    rd.shading = HSO_SHADING_PHONG;
    rd.preintegrate = 1;
    CHECK(hso_render(e.get(), &rd, &image, nullptr) == HSO_OK);
}
