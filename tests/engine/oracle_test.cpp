// The benchmark's oracle (engine/oracle/oracle.h, internal): replaying only the recorded samples
// must give the HSO_ACCEL_NONE image bit for bit, with NONE's lattice-point and termination
// counts, and never more samples than NONE takes.
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "oracle.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

struct OracleImage {
    std::vector<float> f32;
    std::vector<uint8_t> u8;
    hso_render_stats stats{};
    uint64_t recorded_points = 0;
};

hso_image image_of(void *pixels, uint32_t w, uint32_t h, hso_pixel_format f) {
    hso_image im{};
    im.pixels = pixels;
    im.width = w;
    im.height = h;
    im.format = f;
    return im;
}

// Count, record and replay into RGBA32F and RGBA8, as hso-bench does.
OracleImage render_oracle(const Engine &e, const hso_render_desc &rd, uint32_t w, uint32_t h) {
    OracleImage out;
    out.f32.assign(size_t(w) * h * 4, -1.0f);
    out.u8.assign(size_t(w) * h * 4, 0xCD);
    const hso_image f = image_of(out.f32.data(), w, h, HSO_FORMAT_RGBA32F);
    const hso_image u = image_of(out.u8.data(), w, h, HSO_FORMAT_RGBA8);
    std::vector<uint64_t> ray_start(size_t(w) * h + 1);
    REQUIRE(hso::oracle_count(e.get(), &rd, &f, ray_start.data()) == HSO_OK);
    std::vector<hso::OracleRun> runs(ray_start.back());
    const hso::OracleRecording rec{ray_start.data(), runs.data()};
    REQUIRE(hso::oracle_record(e.get(), &rd, &f, rec) == HSO_OK);
    bool runs_valid = true;
    for (const hso::OracleRun &r : runs) {
        runs_valid = runs_valid && r.end > r.begin;
        out.recorded_points += uint64_t(r.end - r.begin);
    }
    CHECK(runs_valid);
    REQUIRE(hso::oracle_render(e.get(), &rd, &f, rec, &out.stats) == HSO_OK);
    REQUIRE(hso::oracle_render(e.get(), &rd, &u, rec, nullptr) == HSO_OK);
    return out;
}

Volume blob_volume() {
    // A bumpy ball with texture: empty corners, translucent shell, opaque core.
    return make_volume(HSO_VOXEL_UINT16, 61, 47, 53, [](uint32_t x, uint32_t y, uint32_t z) {
        const int32_t dx = int32_t(x) - 30, dy = int32_t(y) - 23, dz = int32_t(z) - 26;
        return 40000 - 30 * (dx * dx + dy * dy + dz * dz) + int32_t((x * 7 + y * 13 + z * 29) % 97) * 20;
    });
}

}  // namespace

TEST_CASE("the oracle image equals the unaccelerated image bit for bit") {
    const Volume v = blob_volume();
    for (uint32_t workers : {1u, 2u}) {
        CAPTURE(workers);
        Engine e(engine_desc(v, workers));
        REQUIRE(e.status() == HSO_OK);
        for (int tf = 0; tf < 2; ++tf) {
            CAPTURE(tf);
            // A band (opaque-ish, empty elsewhere) and a ramp (translucent, almost nothing empty).
            set_table(e, tf == 0 ? band_table(0, 40000, 20000, 36000, 0.2f) : ramp_table(15000, 40000, 0.05f));
            for (int view = 0; view < 4; ++view) {
                CAPTURE(view);
                hso_render_desc rd{};
                rd.camera = orbit(v, 35 + 50 * view, 25 - 10 * view, 1.3, view % 2 == 1);
                rd.accelerator = HSO_ACCEL_NONE;
                rd.shading = view >= 2 ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
                rd.step = view == 3 ? 0.3f : 0.5f;
                rd.termination_opacity = view == 1 ? 1.0f : 0.0f;
                rd.background[2] = 0.25f;
                rd.background[3] = 1.0f;
                hso_render_stats none{};
                const std::vector<float> ref_f = render_f32(e, rd, 67, 45, &none);
                const std::vector<uint8_t> ref_u = render_u8(e, rd, 67, 45);
                const OracleImage o = render_oracle(e, rd, 67, 45);
                size_t first = 0;
                CHECK_MESSAGE(same_bits(o.f32, ref_f, &first), "first differing float ", first);
                CHECK(o.u8 == ref_u);
                CHECK(o.stats.rays == none.rays);
                CHECK(o.stats.rays_hit == none.rays_hit);
                CHECK(o.stats.lattice_points == none.lattice_points);
                CHECK(o.stats.terminated == none.terminated);
                CHECK(o.stats.samples == o.recorded_points);
                CHECK(o.stats.samples <= none.samples);
                CHECK(o.stats.skipped == o.stats.lattice_points - o.stats.samples);
                CHECK(o.stats.node_visits == 0);
                CHECK(o.stats.leaps == 0);
            }
        }
    }
}

TEST_CASE("the oracle skips exactly the zero-opacity samples of a band transfer function") {
    // Without termination every non-zero-opacity sample contributes, so the oracle takes the
    // samples any exact skipper must take: fewer than NONE, and at least one per hit ray here.
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 40000, 30000, 40000, 0.1f));
    hso_render_desc rd{};
    rd.camera = orbit(v, 20, 30, 1.3, true);
    rd.termination_opacity = 1.0f;
    rd.accelerator = HSO_ACCEL_HALF_SKEWED;  // the oracle ignores the accelerator
    hso_render_stats hs{};
    const std::vector<float> ref = render_f32(e, rd, 40, 40, &hs);
    const OracleImage o = render_oracle(e, rd, 40, 40);
    CHECK(same_bits(o.f32, ref));
    CHECK(o.stats.samples < hs.samples);
    CHECK(o.stats.samples > 0);
}

TEST_CASE("a recording that no longer matches the scene is refused") {
    const Volume v = blob_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 40000, 20000, 36000, 0.2f));
    hso_render_desc rd{};
    rd.camera = orbit(v, 35, 25, 1.3, false);
    std::vector<float> px(size_t(32) * 32 * 4);
    const hso_image im = image_of(px.data(), 32, 32, HSO_FORMAT_RGBA32F);
    std::vector<uint64_t> ray_start(32 * 32 + 1);
    REQUIRE(hso::oracle_count(e.get(), &rd, &im, ray_start.data()) == HSO_OK);
    std::vector<hso::OracleRun> runs(ray_start.back());
    // A transfer function that makes almost everything contribute changes the run counts.
    set_table(e, ramp_table(0, 40000, 0.05f));
    CHECK(hso::oracle_record(e.get(), &rd, &im, hso::OracleRecording{ray_start.data(), runs.data()}) ==
          HSO_ERROR_INVALID_ARGUMENT);
    CHECK(hso::oracle_count(nullptr, &rd, &im, ray_start.data()) == HSO_ERROR_NULL_POINTER);
    CHECK(hso::oracle_count(e.get(), &rd, &im, nullptr) == HSO_ERROR_NULL_POINTER);
}

namespace {

// The traversal pass against the render, with every accelerator, on the stops traversal_stops
// recorded for rd: the same bounded rays, runs, visits, leaps, shifts and skipped points.
void check_traversal_pass(const Engine &e, hso_render_desc rd, const hso_image &im,
                          const std::vector<hso::RayStop> &stops) {
    for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
        CAPTURE(a);
        rd.accelerator = a;
        hso_render_stats render{}, setup{}, pass{};
        render_f32(e, rd, im.width, im.height, &render);
        REQUIRE(hso::traversal_render(e.get(), &rd, &im, nullptr, hso::TraversalPass::SetUp, &setup) == HSO_OK);
        REQUIRE(hso::traversal_render(e.get(), &rd, &im, stops.data(), hso::TraversalPass::Traverse, &pass) == HSO_OK);
        CHECK(setup.rays_hit == render.rays_hit);
        CHECK(pass.rays_hit == render.rays_hit);
        CHECK(pass.lattice_points == render.lattice_points);
        CHECK(pass.samples == render.samples);
        CHECK(pass.skipped == render.skipped);
        CHECK(pass.node_visits == render.node_visits);
        CHECK(pass.leaps == render.leaps);
        CHECK(pass.level_shifts_down == render.level_shifts_down);
        CHECK(pass.level_shifts_up == render.level_shifts_up);
        CHECK(pass.runs == render.runs);
        CHECK(pass.terminated == render.terminated);
    }
}

}  // namespace

TEST_CASE("the traversal pass counts exactly what the render counts") {
    // The benchmark's traversal-only timing is honest only if the pass does the render's
    // traversal (check_traversal_pass).
    // A small textured ball in a large empty volume: most rays start past a bounded prefix.
    // Four views: perspective, orthographic, shaded, pre-integrated. A ray's runs after its first
    // are long once its opacity is above 0 (run.h), so the pass must also know where that is
    // (hso::RayStop::first_opacity).
    const Volume v = make_volume(HSO_VOXEL_UINT8, 80, 72, 64, [](uint32_t x, uint32_t y, uint32_t z) {
        const int32_t dx = int32_t(x) - 44, dy = int32_t(y) - 30, dz = int32_t(z) - 34;
        const int32_t r2 = dx * dx + dy * dy + dz * dz;
        return r2 < 196 ? 200 - r2 / 2 + int32_t((x * 7 + y * 13 + z * 29) % 23) : 0;
    });
    hso_engine_desc d = engine_desc(v, 2, true);
    d.preintegration = 1;
    Engine e(d);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 120, 255, 0.3f));
    const uint32_t w = 97, h = 83;
    std::vector<float> px(size_t(w) * h * 4);
    const hso_image im = image_of(px.data(), w, h, HSO_FORMAT_RGBA32F);
    for (int view = 0; view < 4; ++view) {
        CAPTURE(view);
        hso_render_desc rd{};
        rd.camera = orbit(v, 30 + 70 * view, 20 - 15 * view, 1.4, view == 1);
        rd.shading = view == 2 ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
        rd.preintegrate = view == 3;
        std::vector<hso::RayStop> stops(size_t(w) * h);
        REQUIRE(hso::traversal_stops(e.get(), &rd, &im, stops.data()) == HSO_OK);
        check_traversal_pass(e, rd, im, stops);
    }
}

TEST_CASE("the traversal pass stops a pre-integrated ray on the point before a run") {
    // A wall of 255 behind empty space, an opaque band over most values and a long step: a
    // ray's last skipped point (0) and the run's first (255) bound a segment opaque enough to
    // terminate the ray, and pre-integration stops it at that segment's front point, the one
    // before the run. The pass must see that stop in the run, not past it.
    const Volume v =
        make_volume(HSO_VOXEL_UINT8, 64, 32, 32, [](uint32_t x, uint32_t, uint32_t) { return x >= 37 ? 255 : 0; });
    hso_engine_desc d = engine_desc(v, 2, true);
    d.preintegration = 1;
    Engine e(d);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 20, 255, 1.0f));
    const uint32_t w = 9, h = 7;
    std::vector<float> px(size_t(w) * h * 4);
    const hso_image im = image_of(px.data(), w, h, HSO_FORMAT_RGBA32F);
    hso_render_desc rd{};
    const double eye[3] = {-40.0, 15.3, 16.2}, target[3] = {40.0, 15.9, 15.1}, up[3] = {0.0, 0.0, 1.0};
    rd.camera = look(true, eye, target, up, 20.0);
    rd.preintegrate = 1;
    rd.step = 3.0f;
    hso_render_stats render{};
    render_f32(e, rd, w, h, &render);
    REQUIRE(render.rays_hit == w * h);
    CHECK(render.terminated == render.rays_hit);  // every ray, on the wall's first segment
    std::vector<hso::RayStop> stops(size_t(w) * h);
    REQUIRE(hso::traversal_stops(e.get(), &rd, &im, stops.data()) == HSO_OK);
    check_traversal_pass(e, rd, im, stops);
}
