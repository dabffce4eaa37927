// The one check every hard case goes through (tests/engine/hard_cases/*_test.cpp and any suite that
// reuses it): render a scene with HSO_ACCEL_NONE, then with every accelerator x leap mode x
// resume policy, and require
//   - the same RGBA32F image, bit for bit (the first differing pixel is reported);
//   - no NaN or infinity anywhere, every channel in [0, 1], every pixel written;
//   - the same rays, rays_hit and lattice_points; samples + skipped == lattice_points;
//   - bounded work: lattice_points <= rays_hit * (longest chord of the box / step + 2),
//     node_visits <= 3 * levels * (lattice_points + HSO_LONG_RUN_POINTS * terminated) (a loop
//     iteration consumes >= 1 lattice point and tests at most two octants per level on the way
//     down plus one per level climbed; a terminated ray was examined at no more than
//     HSO_LONG_RUN_POINTS positions past its last lattice point, because a run is sampled once the
//     traversal has found its end), 0 <= level_shifts_down - level_shifts_up <= rays_hit *
//     (levels - 1) (a ray's level stays in [1, top]), leaps <= skipped; no octant tests at all
//     without an accelerator, and at most one distance-map lookup per lattice point plus
//     HSO_LONG_RUN_POINTS - 1 per terminated ray (the rest of a run past its terminating point);
// and every fourth scene again with the per-pixel lattice jitter on. When the suite runs at a
// SIMD level other than scalar (HSO_TEST_SIMD, test_support.h), each scene's HSO_ACCEL_NONE
// image is also rendered on a scalar engine built from the same desc, and must match the
// level's bit for bit, with every counter equal (the levels' contract in hso.h).
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace hso_hard {

using namespace hso_test;

// How many scenes and renders each category ran (printed by the tally test case).
struct Tally {
    std::map<std::string, uint64_t> scenes, renders;
};
inline Tally &tally() {
    static Tally t;
    return t;
}

// An engine with what the checks need to know about it.
struct Rig {
    Volume volume;
    std::unique_ptr<Engine> engine;
    std::unique_ptr<Engine> scalar;  // the same desc at HSO_SIMD_SCALAR, when `engine` is not
    hso_simd simd = HSO_SIMD_SCALAR;  // the level `engine` runs
    bool distance_map = false;
    uint32_t levels = 0;     // built, top included
    double chord = 0;        // the box diagonal in reference voxels: no ray is longer
    // direction and origin (may be null): the volume's placement in the world (hso.h, ORIENTATION).
    Rig(Volume v, bool dm = true, uint32_t requested_levels = 0, const float *direction = nullptr,
        const float *origin = nullptr)
        : volume(std::move(v)), distance_map(dm) {
        hso_engine_desc desc = engine_desc(volume, 2, dm, requested_levels);
        if (direction) std::copy(direction, direction + 9, desc.volume.direction);
        if (origin) std::copy(origin, origin + 3, desc.volume.origin);
        engine = std::make_unique<Engine>(desc);
        REQUIRE(engine->status() == HSO_OK);
        hso_engine_info info;
        REQUIRE(hso_engine_get_info(engine->get(), &info) == HSO_OK);
        levels = info.octree_levels;
        simd = info.simd;
        if (simd != HSO_SIMD_SCALAR) {
            hso_engine_desc scalar_desc = desc;
            scalar_desc.simd = HSO_SIMD_SCALAR;
            scalar = std::make_unique<Engine>(scalar_desc);
            REQUIRE(scalar->status() == HSO_OK);
        }
        double reference = volume.spacing[0], d2 = 0;
        for (int a = 0; a < 3; ++a) {
            reference = volume.spacing[a] < reference ? volume.spacing[a] : reference;
            const double side = double(volume.dims[a]) * volume.spacing[a];
            d2 += side * side;
        }
        chord = std::sqrt(d2) / reference;
    }
    void table(const Table &t) const {
        set_table(*engine, t);
        if (scalar) set_table(*scalar, t);
    }
};

// What a scene must also show, beyond identity (checked on the unaccelerated image).
struct Expect {
    bool visible = false;          // some pixel has alpha > 0 (the feature appears at all); for
                                   // a group of scenes (run_scenes): in at least one of them
    bool blank = false;            // every pixel equals the background
    bool accel_samples_zero = false;  // a fully transparent function: accelerators sample nothing
    bool one_sample_per_ray = false;  // fully opaque: every hit ray stops at its first point
};

inline std::string pixel_name(size_t index, uint32_t w) {
    const size_t px = index / 4;
    return "pixel (" + std::to_string(px % w) + ", " + std::to_string(px / w) + ") channel " +
           std::to_string(index % 4);
}

// Every value finite and in [0, 1] (premultiplied colour over a background in [0, 1]); the
// -1 fill of render_f32 also catches pixels that were never written.
inline bool image_sane(const std::vector<float> &px, uint32_t w, std::string *why) {
    for (size_t i = 0; i < px.size(); ++i) {
        const float v = px[i];
        if (!std::isfinite(v) || v < 0.0f || v > 1.0f + 1e-5f) {
            *why = pixel_name(i, w) + " is " + std::to_string(v);
            return false;
        }
    }
    return true;
}

inline void check_work(const Rig &rig, const hso_render_stats &s, const hso_render_stats &ref, float step,
                       hso_accelerator accel, const std::string &label) {
    const uint64_t top = rig.levels;
    const double per_ray = rig.chord / double(step) + 2.0;
    CHECK_MESSAGE(double(s.lattice_points) <= double(s.rays_hit) * per_ray,
                  label << ": " << s.lattice_points << " lattice points for " << s.rays_hit << " rays, bound "
                        << per_ray << " each");
    CHECK_MESSAGE(s.rays == ref.rays, label);
    CHECK_MESSAGE(s.rays_hit == ref.rays_hit, label);
    CHECK_MESSAGE(s.lattice_points == ref.lattice_points, label << ": " << s.lattice_points << " vs " << ref.lattice_points);
    CHECK_MESSAGE(s.samples + s.skipped == s.lattice_points,
                  label << ": samples " << s.samples << " + skipped " << s.skipped << " != " << s.lattice_points);
    CHECK_MESSAGE(s.samples <= ref.samples, label);
    CHECK_MESSAGE(s.terminated == ref.terminated, label);
    CHECK_MESSAGE(s.leaps <= s.skipped, label);
    if (accel == HSO_ACCEL_NONE) {
        CHECK_MESSAGE(s.node_visits == 0, label);
        CHECK_MESSAGE(s.skipped == 0, label);
        CHECK_MESSAGE(s.samples == s.lattice_points, label);
    } else if (accel == HSO_ACCEL_DISTANCE_MAP) {
        CHECK_MESSAGE(s.node_visits <= s.lattice_points + (HSO_LONG_RUN_POINTS - 1) * s.terminated,
                      label << ": " << s.node_visits << " lookups for " << s.lattice_points << " lattice points, "
                            << s.terminated << " terminated");
        CHECK_MESSAGE(s.level_shifts_down + s.level_shifts_up == 0, label);
    } else {
        CHECK_MESSAGE(s.node_visits <= 3 * top * (s.lattice_points + HSO_LONG_RUN_POINTS * s.terminated),
                      label << ": " << s.node_visits << " octant tests for " << s.lattice_points << " lattice points, "
                            << s.terminated << " terminated, " << top << " levels");
        CHECK_MESSAGE(s.level_shifts_down >= s.level_shifts_up, label);
        CHECK_MESSAGE(s.level_shifts_down - s.level_shifts_up <= s.rays_hit * (top - 1), label);
    }
}

// One scene with the render desc as given (check_scene below adds the jittered lattice).
inline bool check_one(const Rig &rig, const std::string &category, const std::string &label, hso_render_desc rd,
                      uint32_t w, uint32_t h, const Expect &x) {
    Tally &t = tally();
    const float step = rd.step == 0.0f ? 0.5f : rd.step;
    rd.accelerator = HSO_ACCEL_NONE;
    hso_render_stats ref_stats;
    const std::vector<float> ref = render_f32(*rig.engine, rd, w, h, &ref_stats);
    ++t.renders[category];
    std::string why;
    CHECK_MESSAGE(image_sane(ref, w, &why), label << " | none: " << why);
    check_work(rig, ref_stats, ref_stats, step, HSO_ACCEL_NONE, label + " | none");
    CHECK(ref_stats.rays == uint64_t(w) * h);
    if (rig.scalar) {
        // The level against the scalar reference: the same image and the same counters.
        hso_render_stats scalar_stats;
        const std::vector<float> scalar_ref = render_f32(*rig.scalar, rd, w, h, &scalar_stats);
        ++t.renders[category];
        const std::string slabel = label + " | none, " + simd_level_name(rig.simd) + " vs scalar";
        size_t first = 0;
        if (!same_bits(ref, scalar_ref, &first))
            FAIL_CHECK(slabel << ": " << pixel_name(first, w) << " is " << ref[first] << ", scalar "
                              << scalar_ref[first]);
        std::string differs;
        CHECK_MESSAGE(same_counters(ref_stats, scalar_stats, &differs),
                      slabel << ": " << differs << " | " << simd_level_name(rig.simd) << ": "
                             << counters_text(ref_stats) << " | scalar: " << counters_text(scalar_stats));
    }
    bool any = false;
    for (size_t i = 3; i < ref.size(); i += 4) any = any || ref[i] > 0.0f;
    if (x.visible) CHECK_MESSAGE(any, label << ": nothing is visible");
    if (x.blank) {
        bool all = true;
        for (size_t i = 0; i < ref.size(); ++i) all = all && ref[i] == rd.background[i % 4];
        CHECK_MESSAGE(all, label << ": the image is not just the background");
    }
    if (x.one_sample_per_ray) {
        CHECK_MESSAGE(ref_stats.lattice_points == ref_stats.rays_hit, label);
        CHECK_MESSAGE(ref_stats.terminated == ref_stats.rays_hit, label);
    }
    for (const Variant &var : accelerated_variants(rig.distance_map)) {
        rd.accelerator = var.accel;
        rd.leap = var.leap;
        rd.resume = var.resume;
        hso_render_stats stats;
        const std::vector<float> img = render_f32(*rig.engine, rd, w, h, &stats);
        ++t.renders[category];
        const std::string vlabel = label + " | " + var.name();
        size_t first = 0;
        if (!same_bits(img, ref, &first))
            FAIL_CHECK(vlabel << ": " << pixel_name(first, w) << " is " << img[first] << ", unaccelerated "
                              << ref[first]);
        CHECK_MESSAGE(image_sane(img, w, &why), vlabel << ": " << why);
        check_work(rig, stats, ref_stats, step, var.accel, vlabel);
        if (x.accel_samples_zero) CHECK_MESSAGE(stats.samples == 0, vlabel << ": " << stats.samples << " samples");
    }
    return any;
}

// The check. rd.step 0 means the default 0.5. Every fourth scene is checked a second time with
// hso_render_desc.jitter = 1 (each ray's lattice starts a per-pixel fraction of a step past its
// entry, so the samples leave the faces the scene put them on). Returns whether anything is
// visible (some pixel of the unaccelerated image has alpha > 0).
inline bool check_scene(const Rig &rig, const std::string &category, const std::string &what, hso_render_desc rd,
                        uint32_t w, uint32_t h, const Expect &x = {}) {
    static uint64_t scenes = 0;
    ++tally().scenes[category];
    const bool visible = check_one(rig, category, category + " | " + what, rd, w, h, x);
    if (++scenes % 4 == 0 && rd.jitter == 0) {
        rd.jitter = 1;
        ++tally().scenes[category + " (jittered)"];
        Expect jx = x;
        jx.visible = false;  // jitter moves the samples: visibility may change
        check_one(rig, category + " (jittered)", category + " | " + what + " | jitter", rd, w, h, jx);
    }
    return visible;
}

}  // namespace hso_hard
