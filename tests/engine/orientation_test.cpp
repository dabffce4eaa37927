// The volume desc's direction and origin (hso.h, ORIENTATION): a volume stored flipped, with its
// axes permuted (cyclically, so a transposed matrix would show) or far from the world origin,
// given the matching matrix, renders the picture of the plain volume; cameras and clip planes
// are world space; the identity given explicitly changes no bit; every accelerator still equals
// HSO_ACCEL_NONE; and the matrices the engine refuses.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

// A lopsided blob on a ramp (no symmetry a wrong flip could hide behind), non-cubic dims.
Volume plain_volume() {
    Volume v = make_volume(HSO_VOXEL_UINT8, 20, 14, 11, [](uint32_t x, uint32_t y, uint32_t z) {
        const double dx = x - 6.0, dy = y - 8.5, dz = z - 4.0;
        const double blob = 200.0 * std::exp(-(dx * dx / 18.0 + dy * dy / 8.0 + dz * dz / 6.0));
        return int32_t(blob + 3.0 * x + (hash3(x, y, z, 7) % 9));
    });
    v.spacing[0] = 1.0f;
    v.spacing[1] = 1.5f;
    v.spacing[2] = 0.75f;
    return v;
}

// The same voxels stored with new axis b = old axis perm[b], reversed where flip[b]; *desc gets
// the direction and origin that put every voxel where the plain volume has it (plain volume:
// world = index * spacing).
struct Twin {
    Volume volume;
    float direction[9] = {0};
    float origin[3] = {0, 0, 0};
};
Twin make_twin(const Volume &v, const int perm[3], const bool flip[3]) {
    Twin t;
    t.volume.type = v.type;
    for (int b = 0; b < 3; ++b) {
        t.volume.dims[b] = v.dims[perm[b]];
        t.volume.spacing[b] = v.spacing[perm[b]];
        t.direction[3 * perm[b] + b] = flip[b] ? -1.0f : 1.0f;  // column b: +-(world axis perm[b])
        if (flip[b]) t.origin[perm[b]] = v.spacing[perm[b]] * float(v.dims[perm[b]] - 1);
    }
    const uint32_t *n = t.volume.dims;
    t.volume.storage.assign(size_t(n[0]) * n[1] * n[2], 0);
    auto *out = reinterpret_cast<uint8_t *>(t.volume.storage.data());
    for (uint32_t k = 0; k < n[2]; ++k)
        for (uint32_t j = 0; j < n[1]; ++j)
            for (uint32_t i = 0; i < n[0]; ++i) {
                const uint32_t idx[3] = {i, j, k};
                uint32_t old[3];
                for (int b = 0; b < 3; ++b) old[perm[b]] = flip[b] ? n[b] - 1 - idx[b] : idx[b];
                out[(size_t(k) * n[1] + j) * n[0] + i] = uint8_t(v.get(old[0], old[1], old[2]));
            }
    return t;
}

hso_engine_desc oriented_desc(const Volume &v, const float direction[9], const float origin[3]) {
    hso_engine_desc d = engine_desc(v);
    std::memcpy(d.volume.direction, direction, sizeof d.volume.direction);
    std::memcpy(d.volume.origin, origin, sizeof d.volume.origin);
    return d;
}

// Cameras in the plain volume's world: an oblique perspective and an orthographic view.
std::vector<hso_render_desc> scenes(const Volume &v) {
    std::vector<hso_render_desc> out;
    for (bool ortho : {false, true})
        for (bool phong : {false, true}) {
            hso_render_desc rd{};
            rd.camera = orbit(v, 35.0, 25.0, 1.6, ortho);
            rd.step = 0.5f;
            rd.termination_opacity = 1.0f;  // no early stop, whose threshold a rounding could cross
            rd.shading = phong ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
            out.push_back(rd);
        }
    return out;
}

constexpr uint32_t kSize = 48;

// Every float of every pixel of the twin within this of the plain render. They differ by float
// rounding only: the twin blends each trilinear sample in the opposite order along a flipped
// axis (a + t (b - a) against b + (1 - t) (a - b)), and their rays start from entry points
// rounded to float from different double expressions. Measured: 2.38419e-07 at most (two ulps
// of 1.0), at every SIMD level; the bound is 16 times that.
constexpr float kTwinTolerance = 4e-6f;

}  // namespace

TEST_CASE("a flipped or permuted twin with the matching direction and origin renders the same picture") {
    const Volume plain = plain_volume();
    Engine pe(engine_desc(plain));
    REQUIRE(pe.status() == HSO_OK);
    const Table table = ramp_table(10, 230, 0.15f);
    set_table(pe, table);
    const int identity[3] = {0, 1, 2}, swap_xy[3] = {1, 0, 2}, cycle[3] = {1, 2, 0}, cycle2[3] = {2, 0, 1};
    struct Case {
        const char *name;
        const int *perm;
        bool flip[3];
    };
    const Case cases[] = {{"x flipped", identity, {true, false, false}},
                          {"y and z flipped", identity, {false, true, true}},
                          {"x and y swapped", swap_xy, {false, false, false}},
                          {"axes cycled", cycle, {false, false, false}},
                          {"axes cycled the other way, one flipped", cycle2, {false, true, false}},
                          {"every axis flipped", identity, {true, true, true}}};
    float worst = 0.0f;
    for (const Case &c : cases) {
        CAPTURE(std::string(c.name));
        const Twin twin = make_twin(plain, c.perm, c.flip);
        Engine te(oriented_desc(twin.volume, twin.direction, twin.origin));
        REQUIRE(te.status() == HSO_OK);
        set_table(te, table);
        for (const hso_render_desc &rd : scenes(plain)) {
            CAPTURE(rd.camera.projection);
            CAPTURE(rd.shading);
            hso_render_stats ps, ts;
            const std::vector<float> want = render_f32(pe, rd, kSize, kSize, &ps);
            const std::vector<float> got = render_f32(te, rd, kSize, kSize, &ts);
            const float difference = largest_difference(want, got);
            CHECK(difference <= kTwinTolerance);
            worst = std::fmax(worst, difference);
            CHECK(ts.rays_hit == ps.rays_hit);
            // The same lattice, to within the odd point a ray's set-up rounds across a face.
            CHECK(std::llabs(int64_t(ts.lattice_points) - int64_t(ps.lattice_points)) <= int64_t(ps.rays_hit / 100));
            CHECK(ps.samples > 10000);  // the scene shows the volume
        }
    }
    MESSAGE("largest difference between a twin and the plain volume: " << worst);
}

TEST_CASE("clip planes are world space: the twin clipped by the same plane shows the same cut") {
    const Volume plain = plain_volume();
    Engine pe(engine_desc(plain));
    REQUIRE(pe.status() == HSO_OK);
    const Table table = ramp_table(10, 230, 0.3f);
    set_table(pe, table);
    const int cycle[3] = {1, 2, 0};
    const bool flip[3] = {true, false, true};
    const Twin twin = make_twin(plain, cycle, flip);
    Engine te(oriented_desc(twin.volume, twin.direction, twin.origin));
    REQUIRE(te.status() == HSO_OK);
    set_table(te, table);
    hso_render_desc rd = scenes(plain)[0];
    // Keeps world x <= 8.2 and world z >= 2.4: both planes cut through the blob.
    const float planes[2][4] = {{-1.0f, 0.0f, 0.0f, 8.2f}, {0.0f, 0.2f, 1.0f, -2.4f}};
    std::memcpy(rd.clip_planes, planes, sizeof planes);
    rd.clip_plane_count = 2;
    hso_render_stats ps, ts, unclipped;
    const std::vector<float> want = render_f32(pe, rd, kSize, kSize, &ps);
    const std::vector<float> got = render_f32(te, rd, kSize, kSize, &ts);
    CHECK(largest_difference(want, got) <= kTwinTolerance);
    rd.clip_plane_count = 0;
    render_f32(pe, rd, kSize, kSize, &unclipped);
    CHECK(ps.lattice_points < unclipped.lattice_points * 3 / 4);  // the planes cut a good part away
    CHECK(std::llabs(int64_t(ts.lattice_points) - int64_t(ps.lattice_points)) <= int64_t(ps.rays_hit / 100));
}

TEST_CASE("the identity given explicitly changes no bit; a far origin moves the default camera along") {
    const Volume plain = plain_volume();
    Engine pe(engine_desc(plain));
    REQUIRE(pe.status() == HSO_OK);
    const Table table = ramp_table(10, 230, 0.15f);
    set_table(pe, table);
    const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
    Engine ie(oriented_desc(plain, identity, zero));
    REQUIRE(ie.status() == HSO_OK);
    set_table(ie, table);
    for (const hso_render_desc &rd : scenes(plain)) {
        hso_render_stats a, b;
        const std::vector<float> want = render_f32(pe, rd, kSize, kSize, &a);
        CHECK(same_bits(want, render_f32(ie, rd, kSize, kSize, &b)));
        CHECK(same_counters(a, b));
    }
    // The default camera (all zero) looks at the volume's centre wherever the volume sits.
    const float far[3] = {-3000.25f, 12000.5f, 777.0f};
    Engine fe(oriented_desc(plain, identity, far));
    REQUIRE(fe.status() == HSO_OK);
    set_table(fe, table);
    hso_render_desc rd{};
    rd.termination_opacity = 1.0f;
    hso_render_stats a, b;
    const std::vector<float> want = render_f32(pe, rd, kSize, kSize, &a);
    const std::vector<float> got = render_f32(fe, rd, kSize, kSize, &b);
    CHECK(a.samples > 10000);
    CHECK(largest_difference(want, got) <= kTwinTolerance);
}

TEST_CASE("a rotated volume equals the plain volume seen by the rotated camera") {
    // D rotates 30 degrees about the axis (1, 2, 2) / 3; a camera C in the world sees what the
    // camera D^T (C - origin) sees of the plain volume (computed here in double).
    const Volume plain = plain_volume();
    const double pi = 3.14159265358979323846, angle = 30.0 * pi / 180.0;
    const double u[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0}, c = std::cos(angle), s = std::sin(angle);
    double r[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = (i == j ? c : 0.0) + (1.0 - c) * u[i] * u[j];
    r[0][1] -= s * u[2];
    r[0][2] += s * u[1];
    r[1][0] += s * u[2];
    r[1][2] -= s * u[0];
    r[2][0] -= s * u[1];
    r[2][1] += s * u[0];
    float direction[9];
    for (int i = 0; i < 9; ++i) direction[i] = float(r[i / 3][i % 3]);
    double d[3][3];  // the float matrix the engine sees, for the test's own transform
    for (int i = 0; i < 9; ++i) d[i / 3][i % 3] = direction[i];
    const float origin[3] = {5.0f, -20.0f, 40.0f};
    Engine re(oriented_desc(plain, direction, origin));
    REQUIRE(re.status() == HSO_OK);
    Engine pe(engine_desc(plain));
    REQUIRE(pe.status() == HSO_OK);
    const Table table = ramp_table(10, 230, 0.15f);
    set_table(re, table);
    set_table(pe, table);
    const double eye[3] = {60.0, 10.0, 5.0}, target[3] = {12.0, -5.0, 48.0}, up[3] = {0.0, 0.3, 1.0};
    auto to_volume = [&](const double w[3], bool point, double out[3]) {
        for (int a = 0; a < 3; ++a) {
            out[a] = 0.0;
            for (int b = 0; b < 3; ++b) out[a] += d[b][a] * (w[b] - (point ? origin[b] : 0.0));
        }
    };
    double veye[3], vtarget[3], vup[3];
    to_volume(eye, true, veye);
    to_volume(target, true, vtarget);
    to_volume(up, false, vup);
    hso_render_desc world{}, plain_rd{};
    world.camera = look(false, eye, target, up, 40.0);
    plain_rd.camera = look(false, veye, vtarget, vup, 40.0);
    world.termination_opacity = plain_rd.termination_opacity = 1.0f;
    hso_render_stats a, b;
    const std::vector<float> got = render_f32(re, world, kSize, kSize, &a);
    const std::vector<float> want = render_f32(pe, plain_rd, kSize, kSize, &b);
    CHECK(b.samples > 10000);
    CHECK(largest_difference(want, got) <= kTwinTolerance);
    // A transposed matrix (the inverse rotation) gives another picture.
    float transposed[9];
    for (int i = 0; i < 9; ++i) transposed[i] = direction[(i % 3) * 3 + i / 3];
    Engine te(oriented_desc(plain, transposed, origin));
    REQUIRE(te.status() == HSO_OK);
    set_table(te, table);
    CHECK(largest_difference(want, render_f32(te, world, kSize, kSize)) > 0.05f);
}

TEST_CASE("every accelerator equals none on an oriented volume") {
    const Volume plain = plain_volume();
    const int cycle[3] = {1, 2, 0};
    const bool flip[3] = {false, true, false};
    const Twin twin = make_twin(plain, cycle, flip);
    hso_engine_desc desc = oriented_desc(twin.volume, twin.direction, twin.origin);
    desc.build_distance_map = 1;
    Engine e(desc);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 120, 255, 0.6f));
    for (hso_render_desc rd : scenes(plain)) {
        rd.termination_opacity = 0.0f;
        rd.accelerator = HSO_ACCEL_NONE;
        hso_render_stats ns;
        const std::vector<float> none = render_f32(e, rd, kSize, kSize, &ns);
        for (const Variant &var : accelerated_variants()) {
            CAPTURE(var.name());
            rd.accelerator = var.accel;
            rd.leap = var.leap;
            rd.resume = var.resume;
            hso_render_stats vs;
            CHECK(same_bits(none, render_f32(e, rd, kSize, kSize, &vs)));
            CHECK(vs.lattice_points == ns.lattice_points);
            CHECK(vs.skipped > 0);
        }
    }
}

TEST_CASE("direction matrices the engine refuses") {
    const Volume plain = plain_volume();
    const float zero[3] = {0, 0, 0};
    struct Bad {
        const char *name;
        float direction[9];
        float origin[3];
    };
    const float nan = std::nanf(""), inf = INFINITY;
    const Bad bad[] = {
        {"spacing folded into a column", {2, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}},
        {"sheared", {1, 0.01f, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}},
        {"a zero column", {1, 0, 0, 0, 0, 0, 0, 0, 1}, {0, 0, 0}},
        {"two equal columns", {1, 1, 0, 0, 0, 0, 0, 0, 1}, {0, 0, 0}},
        {"NaN entry", {1, 0, 0, 0, nan, 0, 0, 0, 1}, {0, 0, 0}},
        {"infinite entry", {1, 0, 0, 0, 1, 0, 0, 0, inf}, {0, 0, 0}},
        {"NaN origin", {0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, nan, 0}},
        {"infinite origin", {1, 0, 0, 0, 1, 0, 0, 0, 1}, {-inf, 0, 0}},
    };
    for (const Bad &b : bad) {
        CAPTURE(std::string(b.name));
        hso_engine_desc desc = oriented_desc(plain, b.direction, b.origin);
        hso_memory_requirements req;
        CHECK(hso_engine_memory_requirements(&desc, &req) == HSO_ERROR_INVALID_ORIENTATION);
        CHECK(req.size == 0);
        Engine e(desc);
        CHECK(e.status() == HSO_ERROR_INVALID_ORIENTATION);
    }
    // Cosines as files store them (6 digits) pass; the tolerance is 1e-3 on the dot products.
    const float rounded[9] = {0.866025f, -0.5f, 0, 0.5f, 0.866025f, 0, 0, 0, 1};
    hso_engine_desc desc = oriented_desc(plain, rounded, zero);
    hso_memory_requirements req;
    CHECK(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    const float inside[9] = {1, 0.0009f, 0, 0, 1, 0, 0, 0, 1}, outside[9] = {1, 0.0011f, 0, 0, 1, 0, 0, 0, 1};
    desc = oriented_desc(plain, inside, zero);
    CHECK(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    desc = oriented_desc(plain, outside, zero);
    CHECK(hso_engine_memory_requirements(&desc, &req) == HSO_ERROR_INVALID_ORIENTATION);
    CHECK(std::string(hso_status_string(HSO_ERROR_INVALID_ORIENTATION)).find("orientation") != std::string::npos);
}
