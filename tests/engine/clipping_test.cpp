// Clip planes and the crop box (hso_render_desc.clip_planes, crop, crop_box) against what they
// mean: whole rays kept or removed by a plane along the view, the kept part of a ray sampled on
// the unclipped ray's lattice (so a plane moves nothing it does not cut away), clipping that
// keeps everything changing no bit, and the errors. Accelerator and SIMD-level identity with
// clipping is in accel_identity_test.cpp and simd_levels_test.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

constexpr uint32_t kN = 24;

Volume blob_volume() {
    return make_volume(HSO_VOXEL_UINT8, kN, kN, kN, [](uint32_t x, uint32_t y, uint32_t z) {
        return int32_t(40 + (x * 7 + y * 3 + z * 5) % 200);
    });
}

// Orthographic along +z, one pixel per voxel column through voxel centres: pixel (i, j) looks
// down x = kN - 1 - i, y = kN - 1 - j; lattice z = -0.5 + k * step.
hso_render_desc along_z(float step) {
    hso_render_desc rd{};
    const double eye[3] = {kN / 2.0 - 0.5, kN / 2.0 - 0.5, -40.0}, target[3] = {eye[0], eye[1], 0.0},
                 up[3] = {0.0, 1.0, 0.0};
    rd.camera = look(true, eye, target, up, double(kN));
    rd.step = step;
    rd.termination_opacity = 1.0f;  // no ray stops early: lattice points are the whole kept part
    return rd;
}

void set_plane(hso_render_desc &rd, uint32_t i, float nx, float ny, float nz, float d) {
    rd.clip_planes[i][0] = nx;
    rd.clip_planes[i][1] = ny;
    rd.clip_planes[i][2] = nz;
    rd.clip_planes[i][3] = d;
    rd.clip_plane_count = i + 1 > rd.clip_plane_count ? i + 1 : rd.clip_plane_count;
}

// Lattice points z = -0.5 + k * step inside [-0.5, kN - 0.5] that also lie in [zlo, zhi].
uint64_t points_between(float step, double zlo, double zhi) {
    uint64_t n = 0;
    for (int k = 0; -0.5 + k * double(step) <= kN - 0.5 + 1e-9; ++k) {
        const double z = -0.5 + k * double(step);
        n += z >= zlo - 1e-9 && z <= zhi + 1e-9;
    }
    return n;
}

}  // namespace

TEST_CASE("a plane along the view keeps or removes whole rays, and kept rays change no bit") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(40, 240, 0.2f));
    hso_render_desc rd = along_z(0.5f);
    rd.termination_opacity = 0.0f;
    const std::vector<float> ref = render_f32(e, rd, kN, kN);
    set_plane(rd, 0, 1.0f, 0.0f, 0.0f, -9.3f);  // keeps x >= 9.3
    for (hso_accelerator accel : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED}) {
        CAPTURE(accel);
        rd.accelerator = accel;
        hso_render_stats stats;
        const std::vector<float> img = render_f32(e, rd, kN, kN, &stats);
        uint32_t kept = 0;
        for (uint32_t j = 0; j < kN; ++j)
            for (uint32_t i = 0; i < kN; ++i) {
                const uint32_t x = kN - 1 - i;
                const float *got = &img[4 * (j * kN + i)], *want = &ref[4 * (j * kN + i)];
                for (int c = 0; c < 4; ++c) {
                    if (x >= 10)
                        CHECK(got[c] == want[c]);
                    else
                        CHECK(got[c] == 0.0f);
                }
                kept += x >= 10;
            }
        CHECK(stats.rays_hit == kept);
    }
}

TEST_CASE("clipping that keeps everything changes no bit and no counter") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(40, 240, 0.3f));
    for (const hso_camera &camera : {orbit(v, 30, 20, 1.4, false), orbit(v, 200, -35, 0.3, false, 90)}) {
        hso_render_desc rd{};
        rd.camera = camera;
        rd.jitter = 1;
        hso_render_stats ref_stats, stats;
        const std::vector<float> ref = render_f32(e, rd, 32, 32, &ref_stats);
        set_plane(rd, 0, 0.3f, 1.0f, -0.2f, 1000.0f);  // every voxel is far inside both planes
        set_plane(rd, 1, -1.0f, 0.0f, 0.0f, 1000.0f);
        rd.crop = 1;
        const uint32_t box[6] = {0, kN - 1, 0, kN - 1, 0, kN - 1};
        std::copy(box, box + 6, rd.crop_box);
        CHECK(same_bits(render_f32(e, rd, 32, 32, &stats), ref));
        std::string why;
        CHECK_MESSAGE(same_counters(stats, ref_stats, &why), why);
    }
}

TEST_CASE("a cut across the view keeps the unclipped lattice: the points past the plane, no others") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(40, 240, 0.01f));
    for (float step : {0.5f, 0.7f, 1.3f}) {
        CAPTURE(step);
        for (double zc : {3.0, 7.77, 15.2}) {
            CAPTURE(zc);
            hso_render_desc rd = along_z(step);
            set_plane(rd, 0, 0.0f, 0.0f, 1.0f, float(-zc));  // keeps z >= zc
            hso_render_stats stats;
            render_f32(e, rd, kN, kN, &stats);
            CHECK(stats.lattice_points == uint64_t(kN) * kN * points_between(step, zc, kN));
            // The same cut as a crop box from voxel ceil(zc + 0.5) on, whose cubes start at
            // ceil(zc + 0.5) - 0.5 >= zc, and to the last voxel but two.
            hso_render_desc cropped = along_z(step);
            cropped.crop = 1;
            const uint32_t z0 = uint32_t(std::ceil(zc + 0.5));
            const uint32_t box[6] = {0, kN - 1, 0, kN - 1, z0, kN - 3};
            std::copy(box, box + 6, cropped.crop_box);
            render_f32(e, cropped, kN, kN, &stats);
            CHECK(stats.lattice_points == uint64_t(kN) * kN * points_between(step, z0 - 0.5, kN - 2.5));
        }
    }
    // On that lattice, the MIP of a clipped column is the largest of its samples past the cut:
    // samples sit where the unclipped ray has them (step 1: z = -0.5, 0.5, ...; the first kept
    // one at 8.5 blends voxels 8 and 9 half and half).
    Table grey;
    grey.lo = 0.0f;
    grey.hi = 255.0f;
    grey.rgba = {0, 0, 0, 1, 1, 1, 1, 1};
    set_table(e, grey);
    hso_render_desc rd = along_z(1.0f);
    rd.mode = HSO_MODE_MIP;
    set_plane(rd, 0, 0.0f, 0.0f, 1.0f, -8.2f);
    const std::vector<float> img = render_f32(e, rd, kN, kN);
    double worst = 0.0;
    for (uint32_t j = 0; j < kN; ++j)
        for (uint32_t i = 0; i < kN; ++i) {
            const uint32_t x = kN - 1 - i, y = kN - 1 - j;
            double m = v.get(x, y, kN - 1);
            for (uint32_t z = 8; z + 1 < kN; ++z) m = std::max(m, 0.5 * (v.get(x, y, z) + v.get(x, y, z + 1)));
            worst = std::max(worst, std::fabs(img[4 * (j * kN + i)] - m / 255.0));
        }
    MESSAGE("largest difference from the clipped columns' maxima: " << worst);
    CHECK(worst < 1e-6);
}

TEST_CASE("clipping that removes everything leaves the background") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(40, 240, 0.5f));
    hso_render_desc rd{};
    rd.background[3] = 1.0f;
    rd.background[1] = 0.5f;
    set_plane(rd, 0, 1.0f, 0.0f, 0.0f, -10.0f);   // x >= 10
    set_plane(rd, 1, -1.0f, 0.0f, 0.0f, 9.0f);    // x <= 9
    hso_render_stats stats;
    const std::vector<float> img = render_f32(e, rd, 16, 16, &stats);
    CHECK(stats.rays_hit == 0);
    CHECK(stats.lattice_points == 0);
    for (size_t p = 0; p < img.size(); p += 4) {
        CHECK(img[p + 1] == 0.5f);
        CHECK(img[p + 3] == 1.0f);
    }
}

TEST_CASE("bad clip planes and crop boxes give HSO_ERROR_INVALID_ARGUMENT and leave the image untouched") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(40, 240, 0.5f));
    std::vector<float> pixels(4 * 8 * 8, 3.0f);
    hso_image image{};
    image.pixels = pixels.data();
    image.width = image.height = 8;
    image.format = HSO_FORMAT_RGBA32F;
    const float nan = std::nanf(""), inf = INFINITY;
    struct Bad {
        const char *what;
        void (*apply)(hso_render_desc &);
    };
    const Bad bad[] = {
        {"7 planes", [](hso_render_desc &rd) { rd.clip_plane_count = 7; }},
        {"count 0xffffffff", [](hso_render_desc &rd) { rd.clip_plane_count = 0xffffffffu; }},
        {"a zero normal", [](hso_render_desc &rd) { rd.clip_plane_count = 1; }},
        {"crop 2", [](hso_render_desc &rd) { rd.crop = 2; }},
        {"crop first after last", [](hso_render_desc &rd) {
             rd.crop = 1;
             const uint32_t box[6] = {5, 4, 0, 1, 0, 1};
             std::copy(box, box + 6, rd.crop_box);
         }},
        {"crop beyond the volume", [](hso_render_desc &rd) {
             rd.crop = 1;
             const uint32_t box[6] = {0, kN - 1, 0, kN, 0, kN - 1};
             std::copy(box, box + 6, rd.crop_box);
         }},
    };
    hso_render_stats stats;
    for (const Bad &b : bad) {
        CAPTURE(b.what);
        hso_render_desc rd{};
        b.apply(rd);
        CHECK(hso_render(e.get(), &rd, &image, &stats) == HSO_ERROR_INVALID_ARGUMENT);
    }
    for (float x : {nan, inf, -inf})
        for (int c = 0; c < 4; ++c) {
            CAPTURE(x);
            CAPTURE(c);
            hso_render_desc rd{};
            set_plane(rd, 0, 0.0f, 1.0f, 0.0f, 2.0f);
            rd.clip_planes[0][c] = x;
            CHECK(hso_render(e.get(), &rd, &image, &stats) == HSO_ERROR_INVALID_ARGUMENT);
        }
    CHECK(std::all_of(pixels.begin(), pixels.end(), [](float p) { return p == 3.0f; }));
    // Unused plane slots are not read.
    hso_render_desc rd{};
    rd.clip_planes[3][0] = nan;
    CHECK(hso_render(e.get(), &rd, &image, &stats) == HSO_OK);
}
