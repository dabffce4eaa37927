// Pre-integrated classification (hso_render_desc.preintegrate) against the closed form of the
// emission-absorption integral, and its place in the API: the engine-desc flag, its memory,
// its errors, and the counters that stay as without it. Accelerator identity with
// pre-integration is in accel_identity_test.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

// x-ramp volume: voxel (x, y, z) = 4 x, so along +x the trilinear field runs exactly linearly,
// four values per voxel, through the interior.
constexpr double kSlope = 4.0;
Volume ramp_volume() {
    return make_volume(HSO_VOXEL_UINT8, 64, 8, 8, [](uint32_t x, uint32_t, uint32_t) { return int32_t(4 * x); });
}

// 256 entries over [0, 255] (entry = value), constant colour: opacity `alpha` on
// [120, 120 + plateau], rising linearly over `ramp` values before it and falling over `ramp`
// after it, zero elsewhere. With plateau 4 and ramp 4 the band is 3 voxels of the ramp volume
// wide: thin against steps of 2 and 3, while the table still resolves it.
// `entries` other than 256 sample the same function at value 255 i / (entries - 1).
Table thin_band(float alpha, uint32_t plateau, uint32_t ramp, uint32_t entries = 256) {
    Table t;
    t.lo = 0.0f;
    t.hi = 255.0f;
    t.rgba.assign(4 * size_t(entries), 0.0f);
    for (uint32_t i = 0; i < entries; ++i) {
        const double value = 255.0 * double(i) / double(entries - 1);
        t.rgba[4 * i + 0] = 1.0f;
        t.rgba[4 * i + 1] = 0.5f;
        t.rgba[4 * i + 2] = 0.25f;
        const double below = 120.0 - value, above = value - 120.0 - plateau;
        const double edge = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
        t.rgba[4 * i + 3] = edge >= ramp ? 0.0f : float(alpha * (1.0 - edge / ramp));
    }
    return t;
}

// The exact opacity of a ray crossing the whole band along the ramp volume: optical depth =
// (plateau * tau + 2 * ramp * integral of -ln(1 - alpha s) over s in [0, 1]) / slope, since the
// table's opacity is linear across each ramp and the scalar climbs `slope` values per voxel.
double band_opacity(double alpha, uint32_t plateau, uint32_t ramp) {
    const double tau = -std::log1p(-alpha);
    const double rising = 1.0 + (1.0 - alpha) * std::log1p(-alpha) / alpha;
    return -std::expm1(-(plateau * tau + 2.0 * ramp * rising) / kSlope);
}

// The engine desc for v with pre-integration built (and the distance map, if asked).
hso_engine_desc preintegrating(const Volume &v, bool distance_map = false) {
    hso_engine_desc d = engine_desc(v, 2, distance_map);
    d.preintegration = 1;
    return d;
}

// An orthographic view along +x, 16 x 16 pixels over the y-z face; jitter gives every pixel
// its own lattice phase, so a pixel mean is the error over phases.
hso_render_desc along_x(float step, bool preintegrate) {
    hso_render_desc rd{};
    const double eye[3] = {-50.0, 3.5, 3.5}, target[3] = {32.0, 3.5, 3.5}, up[3] = {0.0, 0.0, 1.0};
    rd.camera = look(true, eye, target, up, 6.0);
    rd.step = step;
    rd.jitter = 1;
    rd.termination_opacity = 1.0f;
    rd.preintegrate = preintegrate ? 1 : 0;
    return rd;
}

// RMS difference of every pixel's opacity and colour from the closed form.
double rms_error(const std::vector<float> &img, double alpha) {
    const double expect[4] = {alpha, 0.5 * alpha, 0.25 * alpha, alpha};
    double sum = 0.0;
    for (size_t i = 0; i < img.size(); ++i) {
        const double d = double(img[i]) - expect[i % 4];
        sum += d * d;
    }
    return std::sqrt(sum / double(img.size()));
}

// The largest opacity of an image.
double largest_opacity(const std::vector<float> &img) {
    double opacity = 0.0;
    for (size_t i = 3; i < img.size(); i += 4) opacity = std::fmax(opacity, double(img[i]));
    return opacity;
}

// Every accelerated variant of rd renders `ref`, bit for bit.
void check_variants_equal(const Engine &e, hso_render_desc rd, uint32_t w, uint32_t h, const std::vector<float> &ref) {
    for (const Variant &var : accelerated_variants()) {
        rd.accelerator = var.accel;
        rd.leap = var.leap;
        rd.resume = var.resume;
        CHECK_MESSAGE(same_bits(render_f32(e, rd, w, h), ref), var.name());
    }
}

}  // namespace

TEST_CASE("pre-integration: a ramp through a thin band matches the closed form, plain sampling does not") {
    const Volume v = ramp_volume();
    Engine e(preintegrating(v));
    REQUIRE(e.status() == HSO_OK);
    for (uint32_t plateau : {0u, 4u}) {
        for (float alpha : {0.1f, 0.5f}) {
            CAPTURE(plateau);
            CAPTURE(alpha);
            set_table(e, thin_band(alpha, plateau, 4));
            const double exact = band_opacity(alpha, plateau, 4);
            for (float step : {1.0f, 2.0f, 3.0f}) {
                CAPTURE(step);
                const double pre = rms_error(render_f32(e, along_x(step, true), 16, 16), exact);
                const double plain = rms_error(render_f32(e, along_x(step, false), 16, 16), exact);
                MESSAGE("plateau " << plateau << " alpha " << alpha << " step " << step << ": exact opacity "
                                   << exact << ", RMS error pre-integrated " << pre << ", plain " << plain);
                // What the table approximates here: each cell's extinction by the mean of its
                // nodes, and the bilinear blend between rows; the scalar runs exactly linearly.
                CHECK(pre < 0.01 * exact);
                if (step >= 2.0f) CHECK(plain > 2.0 * pre);  // the band is thinner than the step
            }
        }
    }
}

TEST_CASE("pre-integration: at a fine step both classifications converge to the same image") {
    const Volume v = ramp_volume();
    Engine e(preintegrating(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(60.0f, 200.0f, 0.05f));
    const std::vector<float> pre = render_f32(e, along_x(0.0625f, true), 16, 16);
    const std::vector<float> plain = render_f32(e, along_x(0.0625f, false), 16, 16);
    double worst = 0.0;
    for (size_t i = 0; i < pre.size(); ++i) worst = std::fmax(worst, std::fabs(double(pre[i]) - plain[i]));
    MESSAGE("largest difference at step 1/16: " << worst);
    CHECK(worst < 2e-3);
}

TEST_CASE("pre-integration: a function finer than the grid converges to plain classification") {
    // hso-render's tables have 4096 entries, so the grid's 256 nodes fall between entries and
    // each cell spans 16 of them. Seen along z, every pixel of the x-ramp volume holds one
    // scalar (4 x), so the image draws the extinction the grid gives each value, band and ramps
    // 2 values wide: the grid must follow the function between its nodes, not blur it.
    const Volume v = ramp_volume();
    Engine e(preintegrating(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, thin_band(0.5f, 2, 2, 4096));
    auto along_z = [](bool preintegrate) {
        hso_render_desc rd{};
        const double eye[3] = {32.0, 3.5, -50.0}, target[3] = {32.0, 3.5, 8.0}, up[3] = {0.0, 1.0, 0.0};
        rd.camera = look(true, eye, target, up, 8.0);
        rd.step = 0.0625f;
        rd.termination_opacity = 1.0f;
        rd.preintegrate = preintegrate ? 1 : 0;
        return rd;
    };
    const std::vector<float> pre = render_f32(e, along_z(true), 512, 8);
    const std::vector<float> plain = render_f32(e, along_z(false), 512, 8);
    double worst = 0.0, band = 0.0;
    for (size_t i = 0; i < pre.size(); ++i) {
        worst = std::fmax(worst, std::fabs(double(pre[i]) - plain[i]));
        band = std::fmax(band, double(plain[i]));
    }
    MESSAGE("4096 entries, largest difference at step 1/16: " << worst << " (largest opacity " << band << ")");
    REQUIRE(band > 0.9);  // the band is in the picture
    CHECK(worst < 2e-3);
}

TEST_CASE("pre-integration: a feature between two grid nodes is drawn, and skipping stays exact") {
    // Opacity only for values 120.3 .. 120.7 of a 4096-entry table: strictly inside the grid
    // cell between nodes 120 and 121, both of which are clear. Segments crossing that cell must
    // composite it, so no accelerator (and no SIMD test for all-clear lanes) may skip it.
    const Volume v = ramp_volume();
    Engine e(preintegrating(v, true));
    REQUIRE(e.status() == HSO_OK);
    Table t;
    t.lo = 0.0f;
    t.hi = 255.0f;
    t.rgba.assign(4 * 4096, 0.0f);
    for (uint32_t i = 0; i < 4096; ++i) {
        const double value = 255.0 * double(i) / 4095.0;
        t.rgba[4 * i + 0] = 1.0f;
        t.rgba[4 * i + 3] = value >= 120.3 && value <= 120.7 ? 0.8f : 0.0f;
    }
    set_table(e, t);
    for (float step : {0.5f, 2.0f}) {
        CAPTURE(step);
        hso_render_desc rd = along_x(step, true);
        rd.accelerator = HSO_ACCEL_NONE;
        const std::vector<float> ref = render_f32(e, rd, 16, 16);
        const double opacity = largest_opacity(ref);
        MESSAGE("step " << step << ": largest opacity of the feature " << opacity);
        CHECK(opacity > 0.05);
        check_variants_equal(e, rd, 16, 16, ref);
    }
}

TEST_CASE("pre-integration: a long step over a thin shell between two transparent intervals, with ray bounds") {
    // Along x: value 0, then a shell of 128 two voxels thick, then 255; only values 110 .. 150
    // are visible, so 0 and 255 lie in two different transparent intervals. At steps longer
    // than the shell's octant in the ray bounds (level 4 here: 16 voxels, widened by a cell) a
    // ray's last point before the visible octant and its first point after it can be
    // neighbours: their segment crosses the shell and must be composited as the unaccelerated
    // render does. The bounds keep both (ray_bounds.h); starting at the first point past the
    // near depth (a ceil for the floor in ray_bounds.cpp) fails here, and so does ending one
    // point earlier (+ 1 for + 2).
    const Volume v = make_volume(HSO_VOXEL_UINT8, 64, 64, 64,
                                 [](uint32_t x, uint32_t, uint32_t) { return x < 30 ? 0 : (x < 32 ? 128 : 255); });
    Engine e(preintegrating(v, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0.0f, 255.0f, 110.0f, 150.0f, 0.8f));
    for (float step : {8.0f, 16.0f, 24.0f, 40.0f}) {
        CAPTURE(step);
        hso_render_desc rd{};
        const double eye[3] = {-50.0, 31.5, 31.5}, target[3] = {32.0, 31.5, 31.5}, up[3] = {0.0, 0.0, 1.0};
        rd.camera = look(true, eye, target, up, 70.0);
        rd.step = step;
        rd.jitter = 1;
        rd.preintegrate = 1;
        rd.accelerator = HSO_ACCEL_NONE;
        const std::vector<float> ref = render_f32(e, rd, 32, 32);
        CHECK(largest_opacity(ref) > 0.05);  // the shell is drawn
        check_variants_equal(e, rd, 32, 32, ref);
    }
}

TEST_CASE("pre-integration: needs the engine flag, costs the table, keeps the counters' laws") {
    const Volume v = ramp_volume();
    hso_engine_desc plain_desc = engine_desc(v), pre_desc = plain_desc;
    pre_desc.preintegration = 1;
    hso_memory_requirements plain_req{}, pre_req{};
    REQUIRE(hso_engine_memory_requirements(&plain_desc, &plain_req) == HSO_OK);
    REQUIRE(hso_engine_memory_requirements(&pre_desc, &pre_req) == HSO_OK);
    // 256 x 256 entries of 4 floats, the nodes' visibility prefix counts, two 8 KiB skip tables
    // (octrees, distance map), the bins' intervals and a byte per octant of C plus 4 (its own
    // HSO_RESUME_HIGHEST levels). (The grid itself is recomputed from the caller's entries when
    // it is needed, not kept.)
    const size_t table = 256 * 256 * 16 + 257 * 4 + 2 * 8192 + 256 * 4 + plain_req.octree_bytes / 2 + 4;
    CHECK(pre_req.size >= plain_req.size + table);
    CHECK(pre_req.size < plain_req.size + table + 6 * 64);  // each of 6 regions 64-byte aligned
    CHECK(pre_req.transfer_function_bytes - plain_req.transfer_function_bytes == pre_req.size - plain_req.size);
    pre_desc.preintegration = 2;
    CHECK(hso_engine_memory_requirements(&pre_desc, &pre_req) == HSO_ERROR_INVALID_ARGUMENT);

    Engine without(plain_desc);
    REQUIRE(without.status() == HSO_OK);
    set_table(without, ramp_table(0.0f, 255.0f, 0.5f));
    std::vector<float> pixels(4 * 8 * 8, -1.0f);
    hso_image image{};
    image.pixels = pixels.data();
    image.width = image.height = 8;
    image.format = HSO_FORMAT_RGBA32F;
    hso_render_desc rd = along_x(1.0f, true);
    CHECK(hso_render(without.get(), &rd, &image, nullptr) == HSO_ERROR_NOT_BUILT);
    rd.preintegrate = 2;
    CHECK(hso_render(without.get(), &rd, &image, nullptr) == HSO_ERROR_INVALID_ARGUMENT);
    for (float p : pixels) CHECK(p == -1.0f);  // nothing written on failure

    // A render that terminates: the segment's front point ends the ray, and every lattice
    // point up to it is sampled or skipped.
    pre_desc.preintegration = 1;
    Engine with(pre_desc);
    REQUIRE(with.status() == HSO_OK);
    set_table(with, thin_band(1.0f, 20, 4));
    for (hso_accelerator accel : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED}) {
        CAPTURE(accel);
        hso_render_desc t = along_x(0.5f, true);
        t.termination_opacity = 0.99f;
        t.jitter = 0;
        t.accelerator = accel;
        hso_render_stats stats{};
        const std::vector<float> img = render_f32(with, t, 8, 8, &stats);
        CHECK(stats.terminated == 64);
        CHECK(stats.samples + stats.skipped == stats.lattice_points);
        if (accel == HSO_ACCEL_NONE) CHECK(stats.samples == stats.lattice_points);
        else CHECK(stats.samples < stats.lattice_points / 4);
        CHECK(img[3] >= 0.99f);
    }
}
