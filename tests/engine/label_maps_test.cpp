// Label maps (hso_transfer_function_desc.labels = 1, hso.h LABEL MAPS): nearest-voxel
// classification never shows a label that is not there (labels 1 and 3 side by side never give
// label 2's colour, which a scalar window over the same voxels does), a voxel-centre ray down a
// column composites its labels' colours in closed form, values that are no entry of the table
// are transparent in every voxel type, a region of one label is lit as facing the eye, and the
// errors: labels outside {0, 1}, projections and pre-integration with a label table.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

// A 4-entry table: 0 transparent, 1 red, 2 green, 3 blue, each with opacity `alpha`.
Table rgb_labels(float alpha) {
    Table t;
    t.labels = 1;
    t.rgba = {0, 0, 0, 0, 1, 0, 0, alpha, 0, 1, 0, alpha, 0, 0, 1, alpha};
    return t;
}

std::vector<hso_camera> oblique_cameras(const Volume &v) {
    std::vector<hso_camera> c;
    for (int i = 0; i < 6; ++i) c.push_back(orbit(v, 17.0 + 61.0 * i, -40.0 + 17.0 * i, 1.3, i % 2 == 0));
    c.push_back(orbit(v, 90, 0, 1.2, true));  // straight across the boundary plane
    return c;
}

}  // namespace

TEST_CASE("labels 1 and 3 side by side: label 2's colour never appears (a scalar window shows it)") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32}) {
        CAPTURE(type);
        const auto label = [](uint32_t x, uint32_t, uint32_t) { return x < 11 ? 1 : 3; };
        const Volume v = type == HSO_VOXEL_FLOAT32
                             ? make_float_volume(23, 17, 19, [&](uint32_t x, uint32_t y, uint32_t z) { return float(label(x, y, z)); })
                             : make_volume(type, 23, 17, 19, label);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, rgb_labels(0.2f));
        double red = 0, blue = 0;
        for (const hso_camera &camera : oblique_cameras(v))
            for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_DISTANCE_MAP})
                for (uint32_t jitter = 0; jitter < 2; ++jitter) {
                    hso_render_desc rd{};
                    rd.camera = camera;
                    rd.accelerator = a;
                    rd.jitter = jitter;
                    rd.step = 0.37f;
                    const std::vector<float> img = render_f32(e, rd, 40, 40);
                    for (size_t p = 0; p < img.size(); p += 4) {
                        REQUIRE_MESSAGE(img[p + 1] == 0.0f, "green at pixel " << p / 4);
                        red += img[p];
                        blue += img[p + 2];
                    }
                }
        CHECK(red > 0.0);
        CHECK(blue > 0.0);
        // The same voxels through a scalar window over 0 .. 3: interpolation between 1 and 3
        // passes through 2, so green shows. (What label tables are for.)
        Table grey = rgb_labels(0.2f);
        grey.labels = 0;
        grey.lo = 0;
        grey.hi = 3;
        set_table(e, grey);
        hso_render_desc rd{};
        rd.camera = orbit(v, 90, 0, 1.2, true);
        const std::vector<float> img = render_f32(e, rd, 40, 40);
        double green = 0;
        for (size_t p = 0; p < img.size(); p += 4) green += img[p + 1];
        CHECK(green > 0.0);
    }
}

// Voxels 0, {1, 2}, {3, 4}, ... of a column hold labels A0, A1, A2, ... (pairs, so that a
// lattice point that float rounding puts a hair off a half-integer still finds its pair). An
// orthographic ray down the column's centre with step 2 samples z = -0.5, 1.5, 3.5, ...: points
// 0 .. M of a 2M + 1 voxel column, whose nearest voxels hold A0 .. AM. The pixel is their
// front-to-back composite with the step-corrected opacities.
TEST_CASE("a voxel-centre ray down a column composites its labels in closed form") {
    const int32_t labels[] = {2, 5, 0, 1, 7, 3, 3, 6, 9, 1, 4};  // 9 is beyond the table: transparent
    const uint32_t m = uint32_t(sizeof labels / sizeof labels[0]) - 1, n = 2 * m + 1;
    const auto label_at = [&](uint32_t, uint32_t, uint32_t z) { return labels[(z + 1) / 2]; };
    Table t;
    t.labels = 1;
    for (uint32_t v = 0; v < 8; ++v) {
        const float a = v == 0 ? 0.0f : 0.05f + 0.1f * float(v);
        t.rgba.insert(t.rgba.end(), {float(v) / 7.0f, 1.0f - float(v) / 7.0f, float(v % 3) / 2.0f, a});
    }
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32}) {
        CAPTURE(type);
        const Volume v = type == HSO_VOXEL_FLOAT32
                             ? make_float_volume(3, 3, n, [&](uint32_t x, uint32_t y, uint32_t z) { return float(label_at(x, y, z)); })
                             : make_volume(type, 3, 3, n, label_at);
        Engine e(engine_desc(v, 1, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, t);
        const double eye[3] = {1, 1, -10}, target[3] = {1, 1, 5}, up[3] = {0, 1, 0};
        for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
            CAPTURE(a);
            hso_render_desc rd{};
            rd.camera = look(true, eye, target, up, 0.5);
            rd.step = 2.0f;
            rd.termination_opacity = 1.0f;
            rd.accelerator = a;
            hso_render_stats stats;
            const std::vector<float> px = render_f32(e, rd, 1, 1, &stats);
            REQUIRE(stats.lattice_points == m + 1);
            double acc[4] = {0, 0, 0, 0};
            for (uint32_t k = 0; k <= m; ++k) {
                const int32_t l = labels[k];
                if (l >= 8) continue;
                const double alpha = 1.0 - std::pow(1.0 - double(t.rgba[4 * l + 3]), 2.0);
                const double w = (1.0 - acc[3]) * alpha;
                for (int c = 0; c < 3; ++c) acc[c] += w * double(t.rgba[4 * l + c]);
                acc[3] += w;
            }
            for (int c = 0; c < 4; ++c) CHECK(double(px[c]) == doctest::Approx(acc[c]).epsilon(1e-5));
        }
    }
}

TEST_CASE("values that are no entry of the table are transparent; label 0 is an entry like any other") {
    const Table t = rgb_labels(0.5f);
    Table visible_zero = t;
    visible_zero.rgba[3] = 0.5f;  // label 0 white-ish: black but opaque
    visible_zero.rgba[0] = 1.0f;
    struct Case {
        hso_voxel_type type;
        float value;
    };
    const Case cases[] = {{HSO_VOXEL_UINT8, 4}, {HSO_VOXEL_UINT8, 255}, {HSO_VOXEL_UINT16, 4000},
                          {HSO_VOXEL_INT16, -1}, {HSO_VOXEL_INT16, -32768}, {HSO_VOXEL_FLOAT32, 2.5f},
                          {HSO_VOXEL_FLOAT32, -1.0f}, {HSO_VOXEL_FLOAT32, NAN}, {HSO_VOXEL_FLOAT32, INFINITY},
                          {HSO_VOXEL_FLOAT32, -INFINITY}, {HSO_VOXEL_FLOAT32, 4.0f}, {HSO_VOXEL_FLOAT32, 1e30f}};
    for (const Case &c : cases) {
        CAPTURE(c.type);
        CAPTURE(c.value);
        // Outside: the value; a ball of label 0 in the middle.
        const auto inside = [](uint32_t x, uint32_t y, uint32_t z) {
            return (x - 8) * (x - 8) + (y - 8) * (y - 8) + (z - 8) * (z - 8) < 16;
        };
        const Volume v = c.type == HSO_VOXEL_FLOAT32
                             ? make_float_volume(17, 17, 17, [&](uint32_t x, uint32_t y, uint32_t z) {
                                   return inside(x, y, z) ? 0.0f : c.value;
                               })
                             : make_volume(c.type, 17, 17, 17, [&](uint32_t x, uint32_t y, uint32_t z) {
                                   return inside(x, y, z) ? 0 : int32_t(c.value);
                               });
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_DISTANCE_MAP}) {
            hso_render_desc rd{};
            rd.camera = orbit(v, 30, 20, 1.5, false);
            rd.accelerator = a;
            set_table(e, t);
            hso_render_stats stats;
            const std::vector<float> empty = render_f32(e, rd, 24, 24, &stats);
            for (float x : empty) REQUIRE(x == 0.0f);
            if (a == HSO_ACCEL_OCTREE) CHECK(stats.skipped > 0);
            set_table(e, visible_zero);  // the ball of label 0 shows, and only the ball
            const std::vector<float> ball = render_f32(e, rd, 24, 24);
            CHECK(ball[(12 * 24 + 12) * 4 + 3] > 0.0f);
            CHECK(ball[3] == 0.0f);  // the corner ray crosses only the outside value
        }
    }
}

TEST_CASE("shading: one label everywhere is lit as facing the eye; boundaries between labels are lit") {
    const Volume flat = make_volume(HSO_VOXEL_UINT8, 20, 18, 16, [](uint32_t, uint32_t, uint32_t) { return 2; });
    Engine e(engine_desc(flat, 2, false));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, rgb_labels(0.1f));
    hso_render_desc rd{};
    rd.camera = orbit(flat, 35, 25, 1.5, false);
    rd.shading = HSO_SHADING_NONE;
    const std::vector<float> plain = render_f32(e, rd, 24, 24);
    rd.shading = HSO_SHADING_PHONG;
    const std::vector<float> lit = render_f32(e, rd, 24, 24);
    CHECK(same_bits(plain, lit));  // zero gradient: ambient + diffuse = 1, no highlight

    // Labels 1 and 3 meeting at a plane inside a block of label 2: the indicator gradients of
    // every label are non-zero at the boundaries, so shading changes the image there.
    const Volume mixed = make_volume(HSO_VOXEL_UINT8, 20, 18, 16, [](uint32_t x, uint32_t y, uint32_t z) {
        if (x > 3 && x < 16 && y > 3 && y < 14 && z > 3 && z < 12) return x < 10 ? 1 : 3;
        return 2;
    });
    Engine m(engine_desc(mixed, 2, false));
    REQUIRE(m.status() == HSO_OK);
    set_table(m, rgb_labels(0.1f));
    rd.shading = HSO_SHADING_NONE;
    const std::vector<float> a = render_f32(m, rd, 24, 24);
    rd.shading = HSO_SHADING_PHONG;
    const std::vector<float> b = render_f32(m, rd, 24, 24);
    CHECK_FALSE(same_bits(a, b));
}

TEST_CASE("errors: labels outside {0, 1}; projections and pre-integration with a label table") {
    const Volume v = label_volume(HSO_VOXEL_UINT8, 16, 16, 16);
    hso_engine_desc d = engine_desc(v, 2, false);
    d.preintegration = 1;
    Engine e(d);
    REQUIRE(e.status() == HSO_OK);
    Table t = label_table(8);
    hso_transfer_function_desc td = t.desc();
    for (uint32_t bad : {2u, 3u, 0x7fffffffu, 0xffffffffu}) {
        td.labels = bad;
        CHECK(hso_engine_set_transfer_function(e.get(), &td) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
    }
    td.labels = 1;
    td.window_lo = NAN;  // ignored for a label table
    td.window_hi = -INFINITY;
    REQUIRE(hso_engine_set_transfer_function(e.get(), &td) == HSO_OK);
    std::vector<float> px(8 * 8 * 4, 0.25f);
    const hso_image im{px.data(), 8, 8, 0, HSO_FORMAT_RGBA32F};
    hso_render_desc rd{};
    hso_render_stats stats;
    for (hso_mode mode : {HSO_MODE_MIP, HSO_MODE_MINIP}) {
        rd.mode = mode;
        CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_ERROR_INVALID_ARGUMENT);
    }
    rd.mode = HSO_MODE_COMPOSITE;
    rd.preintegrate = 1;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_ERROR_INVALID_ARGUMENT);
    for (float x : px) REQUIRE(x == 0.25f);  // nothing written
    CHECK(stats.samples == 0);
    rd.preintegrate = 0;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
    // Back to a scalar table: projections and pre-integration work again.
    set_table(e, ramp_table(0, 12, 0.5f));
    rd.preintegrate = 1;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
    rd.preintegrate = 0;
    rd.mode = HSO_MODE_MIP;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
    // A label table of one entry, and the largest.
    Table one;
    one.labels = 1;
    one.rgba = {1, 1, 1, 0.5f};
    set_table(e, one);
    rd.mode = HSO_MODE_COMPOSITE;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
    set_table(e, label_table(HSO_MAX_TRANSFER_FUNCTION_ENTRIES));
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
}
