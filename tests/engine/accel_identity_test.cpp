// Every accelerator, leap mode and resume policy renders the same RGBA32F image as
// HSO_ACCEL_NONE, bit for bit: on procedural volumes built to trip space leaping (thin
// features on octant faces, lone voxels at node corners, noise), on the small real datasets,
// for cameras that put rays exactly on octant faces, at 45 degrees, grazing the volume's faces,
// close up in perspective and inside the volume, with translucent and isosurface-like transfer
// functions, and after a transfer-function change; and all of that again with pre-integrated
// classification, whose skipping has its own rules (segment_table.h), with maximum and minimum
// intensity projections (skipping what cannot beat a ray's extreme, projection.h), and with
// clip planes and a crop box.
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <string>

#include "support/data_skip.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

// An orthographic camera looking along +axis with one pixel per voxel whose pixel centres land
// exactly on integer coordinates: voxel centres, cell faces, and so octant faces at every level.
// shift -0.5 puts them on half-integers instead, which includes the volume's faces at -0.5.
hso_camera axis_camera(const Volume &v, int axis, uint32_t pixels, float shift = 0.0f) {
    hso_camera c{};
    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    c.target[axis] = 0.5f * v.dims[axis] * v.spacing[axis];
    c.position[axis] = c.target[axis] - 4.0f * v.dims[axis] * v.spacing[axis];
    // With an even pixel count P, centre i sits at target + i + 0.5 - P/2 (in voxels): integers
    // when target is a half-integer. Centre the window on the volume (or its low corner, for
    // the grazing view, so the first column runs along the face).
    for (int a : {u, w}) {
        const float middle = shift < 0.0f ? float(pixels / 2) : float(v.dims[a] / 2);
        c.target[a] = c.position[a] = (middle - 0.5f + shift) * v.spacing[a];
    }
    c.up[w] = 1.0f;
    c.view_height = float(pixels) * v.spacing[w];  // one pixel per voxel (square spacing assumed)
    return c;
}

struct Scene {
    std::string what;
    hso_camera camera;
    uint32_t width, height;
};

std::vector<Scene> camera_set(const Volume &v) {
    std::vector<Scene> s;
    const uint32_t n = 40;  // pixels per axis view: a window of 40 x 40 voxels
    for (int axis = 0; axis < 3; ++axis) {
        s.push_back({"ortho on octant faces, axis " + std::to_string(axis), axis_camera(v, axis, n), n, n});
        // Grazing: rays exactly on the volume's lower faces (-0.5) and along its edges.
        s.push_back({"ortho grazing faces, axis " + std::to_string(axis), axis_camera(v, axis, n, -0.5f), n, n});
    }
    s.push_back({"45 degrees", orbit(v, 45, 0, 1.6, true), 40, 40});
    s.push_back({"space diagonal", orbit(v, 45, 35.2643897, 1.6, false), 40, 40});
    s.push_back({"perspective close-up", orbit(v, 200, 20, 0.7, false, 60), 40, 40});
    s.push_back({"camera inside", orbit(v, 30, -15, 0.15, false, 90), 40, 40});
    s.push_back({"from below, steep", orbit(v, 10, -80, 1.2, false), 40, 40});
    if (reduced_scope()) {  // test_support.h: one scene of each kind of ray
        const size_t kept[] = {0, 3, 7, 9};  // on faces, grazing, space diagonal, camera inside
        std::vector<Scene> few;
        for (size_t i : kept) few.push_back(s[i]);
        return few;
    }
    return s;
}

// What a case sets in the render desc besides the camera, step and accelerator: the mode,
// clipping (nullptr: nothing).
using Tweak = void (*)(hso_render_desc &rd, const Volume &v);

void check_all_equal(const Engine &e, const Volume &v, const std::string &label, bool shade, float step,
                     bool preintegrate = false, Tweak tweak = nullptr) {
    const std::vector<Scene> scenes = camera_set(v);
    for (size_t i = 0; i < scenes.size(); ++i) {
        const Scene &scene = scenes[i];
        hso_render_desc rd{};
        rd.camera = scene.camera;
        rd.jitter = i % 2;  // every other scene starts its lattices off the entry faces
        rd.step = step;
        rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
        rd.accelerator = HSO_ACCEL_NONE;
        rd.preintegrate = preintegrate ? 1 : 0;
        if (tweak) tweak(rd, v);
        hso_render_stats ref_stats;
        const std::vector<float> ref = render_f32(e, rd, scene.width, scene.height, &ref_stats);
        for (const Variant &var : accelerated_variants()) {
            rd.accelerator = var.accel;
            rd.leap = var.leap;
            rd.resume = var.resume;
            hso_render_stats stats;
            const std::vector<float> img = render_f32(e, rd, scene.width, scene.height, &stats);
            size_t first = 0;
            const bool same = same_bits(img, ref, &first);
            if (!same) {
                const size_t px = first / 4;
                FAIL_CHECK(label << std::string(preintegrate ? " (pre-integrated)" : "") << " | " << scene.what << " | " << var.name() << ": pixel ("
                                 << px % scene.width << ", " << px / scene.width << ") channel " << first % 4
                                 << " is " << img[first] << ", unaccelerated " << ref[first]);
            }
            // Lattice points consumed up to termination do not depend on the method, and every
            // one of them was either sampled or leapt over.
            CHECK(stats.lattice_points == ref_stats.lattice_points);
            CHECK(stats.samples + stats.skipped == stats.lattice_points);
            CHECK(stats.samples <= ref_stats.samples);
        }
    }
}

// A sparse scene that trips space leaping: one-voxel planes on octant faces at several levels,
// lone voxels at node corners, a small dense ball.
Volume tricky_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, int32_t high) {
    return make_volume(type, nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        if (x == 32 && y >= 8 && y < 40 && z >= 4 && z < 30) return high;       // plane on a level-5 face
        if (y == 16 && x >= 40 && z < 20) return high / 2;                     // plane on a level-4 face
        if ((x == 8 && y == 8 && z == 8) || (x == 63 && y == 0 && z == 31)) return high;  // node corners
        const int dx = int(x) - 50, dy = int(y) - 40, dz = int(z) - 22;
        if (dx * dx + dy * dy + dz * dz <= 16) return high;                    // a ball
        return 0;
    });
}

// The tricky volume in each integer type: its features' value and a window over the type's values.
struct ProceduralCase {
    hso_voxel_type type;
    int32_t high, window_lo, window_hi;
};
const ProceduralCase kProceduralCases[] = {{HSO_VOXEL_UINT8, 250, 0, 255},
                                           {HSO_VOXEL_UINT16, 60000, 0, 65535},
                                           {HSO_VOXEL_INT16, 3000, -1024, 3071}};

}  // namespace

TEST_CASE("accelerated == unaccelerated on procedural volumes (uint8, uint16, int16)") {
    for (const ProceduralCase &c : kProceduralCases) {
        CAPTURE(c.type);
        const Volume v = tricky_volume(c.type, 64, 48, 37, c.high);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        const float lo = float(c.window_lo), hi = float(c.window_hi), span = hi - lo;
        set_table(e, ramp_table(lo, hi, 0.6f));
        check_all_equal(e, v, "translucent ramp", false, 0.5f);
        set_table(e, band_table(lo, hi, lo + 0.45f * span, lo + 0.55f * span, 1.0f));  // thin iso band
        check_all_equal(e, v, "iso band after a change", true, 0.5f);
    }
}

TEST_CASE("accelerated == unaccelerated with other octree heights and steps") {
    const Volume v = tricky_volume(HSO_VOXEL_UINT8, 64, 64, 64, 255);
    for (uint32_t levels : {1u, 2u, 3u, 6u, 16u}) {
        CAPTURE(levels);
        Engine e(engine_desc(v, 2, true, levels));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, band_table(0, 255, 100, 255, 0.8f));
        for (float step : {0.3f, 1.0f, 3.0f}) {
            CAPTURE(step);
            check_all_equal(e, v, "levels/steps", false, step);
        }
    }
}

namespace {

// The small real datasets and their transfer-function values. Backgrounds from MANIFEST.md:
// tooth sits at 74-79, hydrogen near 0.
struct DatasetCase {
    const char *file;
    float translucent_lo, translucent_hi, iso_lo;
};
const DatasetCase kSmallDatasets[] = {{"tooth_103x94x161_uint8.raw.gz", 100, 255, 130},
                                      {"hydrogen_atom_128x128x128_uint8.raw.gz", 8, 80, 30}};

// f(case, volume) for each small dataset on this machine; a missing one is reported and skipped.
template <class F>
void for_each_small_dataset(F f) {
    for (const DatasetCase &c : kSmallDatasets) {
        CAPTURE(c.file);
        if (!have_dataset(c.file)) {
            skip_for_missing_data("dataset missing, skipped: " + std::string(c.file));
            continue;
        }
        f(c, load_dataset(c.file));
    }
}

}  // namespace

TEST_CASE("accelerated == unaccelerated on the small real datasets") {
    for_each_small_dataset([](const DatasetCase &c, const Volume &v) {
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, ramp_table(c.translucent_lo, c.translucent_hi, 0.3f));
        check_all_equal(e, v, "translucent", false, 0.5f);
        set_table(e, band_table(0, 255, c.iso_lo, 255, 1.0f));
        check_all_equal(e, v, "iso after a change", true, 0.5f);
    });
}

// Pre-integration composites the segments that reach into and out of every run, and the
// octrees sample a skipped point whose values lie in another transparent interval than the
// skipped point before it (the distance map skips one interval only). Functions with two or
// three transparent intervals are the hard case: a skip from one interval to another would
// drop the visible band between them.
Engine preintegrating_engine(const Volume &v, uint32_t levels = 0) {
    hso_engine_desc d = engine_desc(v, 2, true, levels);
    d.preintegration = 1;
    return Engine(d);
}

TEST_CASE("pre-integrated: accelerated == unaccelerated on procedural volumes (uint8, uint16, int16)") {
    for (const ProceduralCase &c : kProceduralCases) {
        CAPTURE(c.type);
        const Volume v = tricky_volume(c.type, 64, 48, 37, c.high);
        Engine e = preintegrating_engine(v);
        REQUIRE(e.status() == HSO_OK);
        const float lo = float(c.window_lo), hi = float(c.window_hi), span = hi - lo;
        set_table(e, ramp_table(lo, hi, 0.6f));
        check_all_equal(e, v, "translucent ramp", false, 0.5f, true);
        // Transparent below and above the band: two intervals.
        set_table(e, band_table(lo, hi, lo + 0.45f * span, lo + 0.55f * span, 1.0f));
        check_all_equal(e, v, "iso band after a change", true, 0.5f, true);
        check_all_equal(e, v, "iso band, step 2", false, 2.0f, true);
        // The volume's background (0) visible, two transparent intervals above it.
        Table t = band_table(lo, hi, lo + 0.2f * span, lo + 0.3f * span, 0.7f, 300);
        for (uint32_t i = 0; i < 3; ++i) t.rgba[4 * i + 3] = 0.05f;
        set_table(e, t);
        check_all_equal(e, v, "visible background, a resampled 300-entry table", false, 1.5f, true);
    }
}

// The case single-interval skipping exists for: a step edge from 0 to `high` with the visible
// band's values only in the two voxels across the edge. At steps above 2 a ray can jump from a
// point at 0 to a point at `high`, both in transparent octants, over the visible ones; the
// segment between them crosses the band, so `none` composites it and an accelerator that
// skipped both points would not (skipping every transparent octant fails here).
TEST_CASE("pre-integrated: accelerated == unaccelerated across a step edge between two transparent intervals") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_INT16}) {
        CAPTURE(type);
        const int32_t high = type == HSO_VOXEL_UINT8 ? 250 : 3000, low = type == HSO_VOXEL_UINT8 ? 0 : -1000;
        const Volume v = make_volume(type, 64, 40, 40, [=](uint32_t x, uint32_t, uint32_t) { return x < 32 ? low : high; });
        Engine e = preintegrating_engine(v);
        REQUIRE(e.status() == HSO_OK);
        const float span = float(high - low);
        set_table(e, band_table(float(low), float(high), float(low) + 0.4f * span, float(low) + 0.6f * span, 0.9f));
        for (float step : {2.5f, 3.0f, 5.0f}) {
            CAPTURE(step);
            check_all_equal(e, v, "step edge", false, step, true);
        }
    }
}

TEST_CASE("pre-integrated: accelerated == unaccelerated with other octree heights and steps") {
    const Volume v = tricky_volume(HSO_VOXEL_UINT8, 64, 64, 64, 255);
    for (uint32_t levels : {1u, 3u, 6u}) {
        CAPTURE(levels);
        Engine e = preintegrating_engine(v, levels);
        REQUIRE(e.status() == HSO_OK);
        set_table(e, band_table(0, 255, 100, 140, 0.8f, 4096));
        for (float step : {0.3f, 1.0f, 3.0f}) {
            CAPTURE(step);
            check_all_equal(e, v, "levels/steps", step > 0.5f, step, true);
        }
    }
}

TEST_CASE("pre-integrated: accelerated == unaccelerated on the small real datasets") {
    for_each_small_dataset([](const DatasetCase &c, const Volume &v) {
        Engine e = preintegrating_engine(v);
        REQUIRE(e.status() == HSO_OK);
        set_table(e, ramp_table(c.translucent_lo, c.translucent_hi, 0.3f));
        check_all_equal(e, v, "translucent", false, 2.0f, true);
        set_table(e, band_table(0, 255, c.iso_lo, c.iso_lo + 6, 1.0f, 4096));  // a thin shell
        check_all_equal(e, v, "thin shell after a change", true, 2.0f, true);
    });
}

// ------------------------------------------------------------------------------------------
// float32 voxels (hso.h, FLOAT VOXELS): the same identities on float volumes, with negative and
// fractional values, tiny and huge ranges, and NaN and +-inf voxels, whose samples classify at
// the transfer function's ends; the octrees must hold those ends in the octants that have them.
// ------------------------------------------------------------------------------------------

namespace {

// tricky_volume's shapes in float: background `low`, features `high`, and (by `extras`) NaN
// holes, +inf and -inf voxels on octant corners and faces, and a noise slab of values across the
// whole [low, high] range.
enum FloatExtras : uint32_t { kNone = 0, kNaN = 1, kPosInf = 2, kNegInf = 4, kNoise = 8 };

Volume tricky_float_volume(float low, float high, uint32_t extras, uint32_t nx = 64, uint32_t ny = 48, uint32_t nz = 37) {
    return make_float_volume(nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> float {
        if ((extras & kNaN) && x >= 16 && x < 24 && y >= 16 && y < 40 && z >= 8 && z < 12) return NAN;  // a hole
        if ((extras & kNaN) && x == 32 && y == 24 && z == 16) return NAN;             // on a level-5 face
        if ((extras & kPosInf) && ((x == 16 && y == 16 && z == 16) || (x == 5 && y == 40 && z == 30))) return INFINITY;
        if ((extras & kNegInf) && ((x == 48 && y == 8 && z == 24) || (x == 0 && y == 0 && z == 0))) return -INFINITY;
        if ((extras & kNoise) && z >= 30 && z < 33) {
            const double f = double(hash3(x, y, z, 5) % 1000) / 999.0;
            return float(double(low) + f * (double(high) - double(low)));
        }
        if (x == 32 && y >= 8 && y < 40 && z >= 4 && z < 30) return high;
        if (y == 16 && x >= 40 && z < 20) return float(0.5 * double(low) + 0.5 * double(high));
        if ((x == 8 && y == 8 && z == 8) || (x == 63 && y == 0 && z == 31)) return high;
        const int dx = int(x) - 50, dy = int(y) - 40, dz = int(z) - 22;
        if (dx * dx + dy * dy + dz * dz <= 16) return high;
        return low;
    });
}

struct FloatCase {
    const char *what;
    float low, high;
    uint32_t extras;
};

const FloatCase kFloatCases[] = {
    {"negative to positive, fractional", -1.75f, 2.5f, kNoise},
    {"NaN holes", 0.0f, 1.0f, kNaN | kNoise},
    {"+inf and -inf voxels", -3.0f, 7.0f, kPosInf | kNegInf},
    {"NaN and inf together", 100.0f, 101.0f, kNaN | kPosInf | kNegInf | kNoise},
    {"tiny range", 1e-30f, 3e-30f, kNoise},
    {"tiny range near one", 1.0f, 1.0f + 8 * 1.1920929e-7f, kNoise},
    {"huge range, +-3e38 (the blend overflows)", -3e38f, 3e38f, kNoise},
    {"huge positive values", 1e38f, 3.2e38f, kNoise | kNaN},
};

// Windows over the case's range: a ramp with entry 0 transparent, a band, and one whose first
// entry is visible (NaN and -inf samples show then).
void check_float_case(const Engine &e, const Volume &v, const FloatCase &c, bool preintegrate) {
    const float lo = c.low, hi = c.high;
    const float span = float(double(hi) - double(lo));
    // A window over a range wider than FLT_MAX: +-1.5e38 (the next test case takes a wider one).
    const float wlo = std::isfinite(span) ? lo : -1.5e38f, whi = std::isfinite(span) ? hi : 1.5e38f;
    set_table(e, ramp_table(wlo, whi, 0.6f));
    check_all_equal(e, v, std::string(c.what) + ", ramp", false, 0.5f, preintegrate);
    set_table(e, band_table(wlo, whi, float(wlo + 0.45 * (double(whi) - wlo)), float(wlo + 0.55 * (double(whi) - wlo)), 1.0f));
    check_all_equal(e, v, std::string(c.what) + ", band", true, 0.5f, preintegrate);
    Table t = band_table(wlo, whi, float(wlo + 0.7 * (double(whi) - wlo)), whi, 0.5f);
    t.rgba[0] = 1.0f;
    t.rgba[3] = 0.3f;  // entry 0 visible: NaN and -inf samples show
    set_table(e, t);
    check_all_equal(e, v, std::string(c.what) + ", visible low end", false, preintegrate ? 1.5f : 0.5f, preintegrate);
}

}  // namespace

TEST_CASE("float32: accelerated == unaccelerated with negative, tiny, huge, NaN and inf voxels") {
    for (const FloatCase &c : kFloatCases) {
        CAPTURE(c.what);
        const Volume v = tricky_float_volume(c.low, c.high, c.extras);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        check_float_case(e, v, c, false);
    }
}

TEST_CASE("float32 pre-integrated: accelerated == unaccelerated with negative, tiny, huge, NaN and inf voxels") {
    for (const FloatCase &c : kFloatCases) {
        CAPTURE(c.what);
        const Volume v = tricky_float_volume(c.low, c.high, c.extras);
        Engine e = preintegrating_engine(v);
        REQUIRE(e.status() == HSO_OK);
        check_float_case(e, v, c, true);
    }
}

// A window wider than FLT_MAX: the classifier's s - lo overflows to +inf in float for every
// sample above FLT_MAX + lo, which then takes the last entry, however far below window_hi its
// double position lies (fuzz_render, CI stop 36: the octree skipped a ray `none` composited).
// Here the voxels 0 .. 1e38 reach the visible last entry through that overflow only: at their
// double positions (0.45 .. 0.66 of each window below) the band is transparent.
TEST_CASE("float32: a window wider than FLT_MAX, where s - lo overflows to +inf") {
    const Volume v = tricky_float_volume(0.0f, 1e38f, kNoise);
    const float windows[][2] = {{-3.2768e38f, 3.2767e38f}, {-FLT_MAX, FLT_MAX}, {-2.5e38f, 3e38f}};
    for (int preintegrate = 0; preintegrate < 2; ++preintegrate) {
        CAPTURE(preintegrate);
        Engine e = preintegrate ? preintegrating_engine(v) : Engine(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        for (int i = 0; i < 6; ++i) {
            const float *w = windows[i / 2];
            const uint32_t entries = i % 2 ? 256u : 8u;
            CAPTURE(w[0]);
            CAPTURE(w[1]);
            CAPTURE(entries);
            REQUIRE(std::isinf(w[1] - w[0]));
            REQUIRE(std::isinf(1e38f - w[0]));   // the voxels' top overflows
            Table t = band_table(0.0f, 1.0f, 0.9f, 1.0f, 0.8f, entries);  // the top tenth visible
            t.lo = w[0];
            t.hi = w[1];
            set_table(e, t);
            check_all_equal(e, v, "window wider than FLT_MAX", preintegrate == 0, 0.5f, preintegrate == 1);
            hso_render_desc rd{};
            rd.camera = orbit(v, 30, 20, 1.5, false);
            rd.accelerator = HSO_ACCEL_NONE;
            rd.preintegrate = uint32_t(preintegrate);
            const std::vector<float> img = render_f32(e, rd, 32, 32);
            double sum = 0;
            for (float x : img) sum += x;
            CHECK_MESSAGE(sum > 0.0, "nothing visible: the overflow to the last entry did not happen");
        }
    }
}

TEST_CASE("float32: degenerate volumes (all equal, all NaN, all +inf, one voxel) render the same with every accelerator") {
    struct Degenerate {
        const char *what;
        float value;
    };
    for (const Degenerate &d : {Degenerate{"all 0.25", 0.25f}, Degenerate{"all NaN", NAN}, Degenerate{"all +inf", INFINITY},
                                Degenerate{"all -inf", -INFINITY}, Degenerate{"all -3e38", -3e38f}}) {
        CAPTURE(d.what);
        for (uint32_t n : {1u, 2u, 17u}) {
            CAPTURE(n);
            const Volume v = make_float_volume(n, n, n, [=](uint32_t, uint32_t, uint32_t) { return d.value; });
            Engine e(engine_desc(v, 2, true));
            REQUIRE(e.status() == HSO_OK);
            for (int visible_low = 0; visible_low < 2; ++visible_low) {
                Table t = ramp_table(0.0f, 1.0f, 0.7f);
                if (visible_low) t.rgba[3] = 0.4f;
                set_table(e, t);
                check_all_equal(e, v, d.what, visible_low == 1, 0.5f);
            }
        }
    }
}

// NaN and inf voxels inside octants whose finite values are all transparent: only the octree's
// rule for them (float_range.h) keeps those octants from being skipped. One function shows only
// the first entry (NaN and -inf samples), one only the last (+inf samples); both must show
// something, and every accelerator must show exactly what `none` does.
TEST_CASE("float32: NaN and inf voxels among transparent values are never skipped when visible") {
    const Volume v = make_float_volume(40, 36, 33, [](uint32_t x, uint32_t y, uint32_t z) -> float {
        if (x >= 10 && x < 14 && y >= 10 && y < 30 && z >= 12 && z < 15) return NAN;
        if (x == 25 && y == 20 && z == 16) return INFINITY;
        if (x == 30 && y == 9 && z == 20) return -INFINITY;
        if (x == 31 && y == 27 && z == 7) return INFINITY;
        return 0.5f;
    });
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    hso_engine_info info;
    REQUIRE(hso_engine_get_info(e.get(), &info) == HSO_OK);
    CHECK(info.value_min == 0.5f);  // finite voxels only
    CHECK(info.value_max == 0.5f);
    for (int end = 0; end < 2; ++end) {
        CAPTURE(end);
        Table t = constant_table(0.2f, 0.9f, 0.4f, 0.0f);
        t.rgba.resize(4 * 64, 0.0f);
        for (uint32_t i = 0; i < 64; ++i) t.rgba[4 * i] = 0.8f;
        t.rgba[end ? 4 * 63 + 3 : 3] = 0.9f;
        t.lo = 0.0f;
        t.hi = 1.0f;
        set_table(e, t);
        check_all_equal(e, v, end ? "last entry visible" : "first entry visible", end == 1, 0.5f);
        hso_render_desc rd{};
        rd.camera = orbit(v, 30, 20, 1.5, false);
        rd.accelerator = HSO_ACCEL_OCTREE;
        hso_render_stats stats;
        const std::vector<float> img = render_f32(e, rd, 48, 48, &stats);
        double sum = 0;
        for (float x : img) sum += x;
        CHECK_MESSAGE(sum > 0.0, "nothing visible: the non-finite voxels were skipped or never classified");
        CHECK(stats.skipped > 0);  // and the transparent octants were skipped
    }
}

TEST_CASE("float32: the octree skips transparent space on float volumes") {
    const Volume v = tricky_float_volume(-2.0f, 5.0f, kNaN);
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    hso_engine_info info;
    REQUIRE(hso_engine_get_info(e.get(), &info) == HSO_OK);
    CHECK(info.value_min == -2.0f);
    CHECK(info.value_max == 5.0f);
    set_table(e, band_table(-2.0f, 5.0f, 1.0f, 5.0f, 0.8f));
    for (const Variant &var : accelerated_variants()) {
        CAPTURE(var.name());
        hso_render_desc rd{};
        rd.camera = orbit(v, 30, 20, 1.5, false);
        rd.accelerator = var.accel;
        rd.leap = var.leap;
        rd.resume = var.resume;
        hso_render_stats stats;
        render_f32(e, rd, 40, 40, &stats);
        CHECK(stats.skipped > stats.samples);  // mostly empty space
    }
}

// Pre-integration across a NaN or -inf region inside transparent values far from the window's
// low end (found by fuzz_render): a segment from a NaN sample (table position 0) to the
// background runs over the whole table, visible band included, although both ends are in
// transparent bins. The NaN bin and the finite bins are separate intervals then, and an octant
// holding both is not skipped.
TEST_CASE("float32 pre-integrated: NaN and -inf regions next to transparent values high in the window") {
    for (float hole : {NAN, -INFINITY, INFINITY}) {
        CAPTURE(hole);
        const Volume v = make_float_volume(24, 20, 18, [=](uint32_t x, uint32_t y, uint32_t z) -> float {
            const int dx = int(x) - 12, dy = int(y) - 10, dz = int(z) - 9;
            return dx * dx + dy * dy + dz * dz < 30 ? hole : 0.9f;
        });
        Engine e = preintegrating_engine(v);
        REQUIRE(e.status() == HSO_OK);
        Table t = band_table(0.0f, 1.0f, 0.4f, 0.6f, 0.8f);  // both ends transparent
        set_table(e, t);
        check_all_equal(e, v, "band between a hole and the background", false, 1.0f, true);
        check_all_equal(e, v, "band between a hole and the background, step 2", true, 2.0f, true);
    }
}

namespace {

// Two oblique planes through the volume (world space) and a crop box that trims every axis.
void clip_obliquely(hso_render_desc &rd, const Volume &v) {
    const float size[3] = {v.dims[0] * v.spacing[0], v.dims[1] * v.spacing[1], v.dims[2] * v.spacing[2]};
    rd.clip_plane_count = 2;
    const float planes[2][4] = {{1.0f, 0.3f, -0.2f, -0.35f * size[0]}, {-0.2f, -1.0f, 0.45f, 0.8f * size[1]}};
    for (int i = 0; i < 2; ++i)
        for (int c = 0; c < 4; ++c) rd.clip_planes[i][c] = planes[i][c];
    rd.crop = 1;
    const uint32_t box[6] = {3, v.dims[0] - 5, 1, v.dims[1] - 1, 0, v.dims[2] - 7};
    for (int i = 0; i < 6; ++i) rd.crop_box[i] = box[i];
}
void mip(hso_render_desc &rd, const Volume &) { rd.mode = HSO_MODE_MIP; }
void minip(hso_render_desc &rd, const Volume &) { rd.mode = HSO_MODE_MINIP; }
void mip_clipped(hso_render_desc &rd, const Volume &v) {
    clip_obliquely(rd, v);
    rd.mode = HSO_MODE_MIP;
}

}  // namespace

// Projections: the octrees skip octants that cannot beat a ray's extreme so far, and a ray
// stops at the end of its clamp range. The tricky volume is mostly 0 with bright features, so
// MIP skips a lot once a ray has met one; MinIP with a window above 0 stops at the first 0.
TEST_CASE("projections: accelerated == unaccelerated on procedural volumes (uint8, uint16, int16)") {
    for (const ProceduralCase &c : kProceduralCases) {
        CAPTURE(c.type);
        const Volume v = tricky_volume(c.type, 64, 48, 37, c.high);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        const float lo = float(c.window_lo), hi = float(c.window_hi), span = hi - lo;
        set_table(e, ramp_table(lo, hi, 0.6f));
        check_all_equal(e, v, "MIP", false, 0.5f, false, mip);
        check_all_equal(e, v, "MinIP", false, 0.5f, false, minip);
        check_all_equal(e, v, "MIP, clipped", false, 1.5f, false, mip_clipped);
        // A window that starts above the background: rays begin at the window's low end, so
        // the octrees skip the zeros from the first point on.
        set_table(e, ramp_table(lo + 0.3f * span, hi, 1.0f));
        check_all_equal(e, v, "MIP, window above the background", false, 0.7f, false, mip);
        check_all_equal(e, v, "MinIP, window above the background", false, 0.7f, false, minip);
    }
}

TEST_CASE("projections: accelerated == unaccelerated with other octree heights and steps") {
    const Volume v = make_volume(HSO_VOXEL_UINT8, 64, 64, 64, [](uint32_t x, uint32_t y, uint32_t z) {
        return int32_t(hash3(x / 3, y / 5, z / 2, 7) % 200);  // blocky noise: every range of values
    });
    for (uint32_t levels : {1u, 3u, 6u}) {
        CAPTURE(levels);
        Engine e(engine_desc(v, 2, true, levels));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, ramp_table(20, 230, 1.0f));
        for (float step : {0.3f, 1.0f, 3.0f}) {
            CAPTURE(step);
            check_all_equal(e, v, "MIP levels/steps", false, step, false, mip);
            check_all_equal(e, v, "MinIP levels/steps", false, step, false, minip);
        }
    }
}

TEST_CASE("clipping: accelerated == unaccelerated on procedural volumes and the small real datasets") {
    const Volume v = tricky_volume(HSO_VOXEL_INT16, 64, 48, 37, 3000);
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(-1024, 3071, 0.6f));
    check_all_equal(e, v, "clipped ramp", false, 0.5f, false, clip_obliquely);
    set_table(e, band_table(-1024, 3071, 1000, 2000, 1.0f));
    check_all_equal(e, v, "clipped iso band, shaded", true, 0.5f, false, clip_obliquely);
    for_each_small_dataset([](const DatasetCase &c, const Volume &dv) {
        hso_engine_desc d = engine_desc(dv, 2, true);
        d.preintegration = 1;
        Engine de(d);
        REQUIRE(de.status() == HSO_OK);
        set_table(de, band_table(0, 255, c.iso_lo, 255, 1.0f));
        check_all_equal(de, dv, "clipped iso", true, 0.5f, false, clip_obliquely);
        check_all_equal(de, dv, "clipped iso, pre-integrated", false, 2.0f, true, clip_obliquely);
        set_table(de, ramp_table(c.translucent_lo, c.translucent_hi, 0.3f));
        check_all_equal(de, dv, "MIP", false, 0.5f, false, mip);
        check_all_equal(de, dv, "MinIP", false, 0.5f, false, minip);
        check_all_equal(de, dv, "MIP, clipped", false, 1.0f, false, mip_clipped);
    });
}

// Projections of float voxels: NaN never wins (it counts as the window's losing end), +inf ends
// a MIP and -inf a MinIP; the octrees' end bins for NaN and infinities must keep those octants
// from being skipped wrongly.
TEST_CASE("projections: float32 with negative, tiny, huge, NaN and inf voxels") {
    for (const FloatCase &c : kFloatCases) {
        CAPTURE(c.what);
        const Volume v = tricky_float_volume(c.low, c.high, c.extras);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        const float span = float(double(c.high) - double(c.low));
        const float wlo = std::isfinite(span) ? c.low : -1.5e38f, whi = std::isfinite(span) ? c.high : 1.5e38f;
        set_table(e, ramp_table(wlo, whi, 1.0f));
        check_all_equal(e, v, std::string(c.what) + ", MIP", false, 0.5f, false, mip);
        check_all_equal(e, v, std::string(c.what) + ", MinIP", false, 0.5f, false, minip);
        check_all_equal(e, v, std::string(c.what) + ", MIP clipped", false, 1.0f, false, mip_clipped);
        // A window inside the values: the clamps at both ends are used.
        set_table(e, ramp_table(float(wlo + 0.3 * (double(whi) - wlo)), float(wlo + 0.6 * (double(whi) - wlo)), 1.0f));
        check_all_equal(e, v, std::string(c.what) + ", MIP, narrow window", false, 0.5f, false, mip);
        check_all_equal(e, v, std::string(c.what) + ", MinIP, narrow window", false, 0.5f, false, minip);
        // A window wider than FLT_MAX (s - lo overflows to +inf in float above FLT_MAX + lo).
        set_table(e, ramp_table(-3.2768e38f, 3.2767e38f, 1.0f));
        check_all_equal(e, v, std::string(c.what) + ", MIP, window wider than FLT_MAX", false, 0.5f, false, mip);
        check_all_equal(e, v, std::string(c.what) + ", MinIP, window wider than FLT_MAX", false, 0.5f, false, minip);
    }
}

// Label tables (hso.h LABEL MAPS): nearest-voxel classification, the octrees' label
// transparency and the distance map built from it; unshaded and shaded (indicator gradients),
// clipped too, in every voxel type, with a small table (values beyond it transparent) and a full
// 256-entry one; and the octree must actually skip the transparent half.
TEST_CASE("label maps: accelerated == unaccelerated, uint8 / uint16 / int16 / float32, shaded and clipped") {
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32}) {
        CAPTURE(type);
        const Volume v = label_volume(type, 64, 48, 37);
        Engine e(engine_desc(v, 2, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, label_table(8));
        check_all_equal(e, v, "labels, 8 entries", false, 0.5f);
        check_all_equal(e, v, "labels, 8 entries, shaded", true, 0.7f);
        check_all_equal(e, v, "labels, clipped, shaded", true, 0.5f, false, clip_obliquely);
        set_table(e, label_table(256, 5));
        check_all_equal(e, v, "labels, 256 entries, shaded", true, 1.0f);
        hso_render_desc rd{};
        rd.camera = orbit(v, 30, 20, 1.5, false);
        hso_render_stats stats;
        render_f32(e, rd, 32, 32, &stats);
        // uint8 bins are the labels themselves; the other types' bins here are wide (values up to
        // 30000, 1e30, inf), so the background shares its bin with visible labels.
        if (type == HSO_VOXEL_UINT8) CHECK(stats.skipped > 0);
        CHECK(stats.samples > 0);
    }
    // Labels 0 .. 12 in 16-bit and float voxels: narrow bins, and the octree skips the background.
    for (hso_voxel_type type : {HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32}) {
        CAPTURE(type);
        const Volume v = make_volume(HSO_VOXEL_UINT8, 64, 48, 37, [](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
            const uint32_t h = hash3(x, y, z, 11);
            if (x > 20 && x < 44 && y > 10 && y < 30 && z > 5 && z < 30) return int32_t(1 + h % 12);
            return 0;
        });
        Volume typed = type == HSO_VOXEL_FLOAT32
                           ? make_float_volume(64, 48, 37, [&](uint32_t x, uint32_t y, uint32_t z) { return float(v.get(x, y, z)); })
                           : make_volume(type, 64, 48, 37, [&](uint32_t x, uint32_t y, uint32_t z) { return v.get(x, y, z); });
        Engine e(engine_desc(typed, 2, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, label_table(8, 2));
        check_all_equal(e, typed, "labels 0 .. 12, shaded", true, 0.5f);
        hso_render_desc rd{};
        rd.camera = orbit(typed, 30, 20, 1.5, false);
        hso_render_stats stats;
        render_f32(e, rd, 32, 32, &stats);
        CHECK(stats.skipped > 0);
    }
}
