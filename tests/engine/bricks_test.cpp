// Bricks (hso.h, BRICKS): a volume rendered as 1, 2, 4, 6 or 8 bricks, odd splits included, each
// an engine on its own voxels plus ghost layers, composited front to back in visibility order,
// equals the single-volume render to within float rounding, and its bricks share out the
// global lattice exactly (their lattice points add up to the whole volume's); every
// accelerator equals none on every brick; the bricks the engine refuses.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

constexpr uint32_t kGhost = 2;  // enough for shading's gradients
constexpr uint32_t kSize = 40;

Volume global_volume() {
    Volume v = make_volume(HSO_VOXEL_UINT8, 37, 29, 23, [](uint32_t x, uint32_t y, uint32_t z) {
        const double dx = x - 15.0, dy = y - 13.0, dz = z - 10.0;
        const double blob = 210.0 * std::exp(-(dx * dx / 60.0 + dy * dy / 40.0 + dz * dz / 30.0));
        return int32_t(blob + (hash3(x, y, z, 3) % 25));
    });
    v.spacing[0] = 1.0f;
    v.spacing[1] = 1.25f;
    v.spacing[2] = 0.8f;
    return v;
}

struct Brick {
    uint32_t first[3], end[3];  // owned global voxels
    uint32_t offset[3];         // held: offset .. offset + held dims
    Volume voxels;
};

// The bricks of a grid with the given split positions per axis (owned voxels), each holding
// kGhost ghost layers where it is not at the volume's face.
std::vector<Brick> make_bricks(const Volume &v, const std::array<std::vector<uint32_t>, 3> &splits) {
    std::array<std::vector<uint32_t>, 3> cuts;
    for (int a = 0; a < 3; ++a) {
        cuts[a].push_back(0);
        for (uint32_t s : splits[a]) cuts[a].push_back(s);
        cuts[a].push_back(v.dims[a]);
    }
    std::vector<Brick> out;
    for (size_t i = 0; i + 1 < cuts[0].size(); ++i)
        for (size_t j = 0; j + 1 < cuts[1].size(); ++j)
            for (size_t k = 0; k + 1 < cuts[2].size(); ++k) {
                Brick b;
                const size_t idx[3] = {i, j, k};
                uint32_t held[3];
                for (int a = 0; a < 3; ++a) {
                    b.first[a] = cuts[a][idx[a]];
                    b.end[a] = cuts[a][idx[a] + 1];
                    b.offset[a] = b.first[a] >= kGhost ? b.first[a] - kGhost : 0;
                    held[a] = std::min(b.end[a] + kGhost, v.dims[a]) - b.offset[a];
                }
                b.voxels = make_volume(v.type, held[0], held[1], held[2], [&](uint32_t x, uint32_t y, uint32_t z) {
                    return v.get(x + b.offset[0], y + b.offset[1], z + b.offset[2]);
                });
                for (int a = 0; a < 3; ++a) b.voxels.spacing[a] = v.spacing[a];
                out.push_back(std::move(b));
            }
    return out;
}

hso_engine_desc brick_desc(const Volume &global, const Brick &b, bool distance_map = false) {
    hso_engine_desc d = engine_desc(b.voxels, 2, distance_map);
    for (int a = 0; a < 3; ++a) {
        d.volume.global_dims[a] = global.dims[a];
        d.volume.brick_offset[a] = b.offset[a];
        d.volume.owned_first[a] = b.first[a];
        d.volume.owned_end[a] = b.end[a];
    }
    return d;
}

// Front-to-back order for the grid seen from the camera: per axis, the bricks' slabs nearest
// the eye first (orthographic: in the view direction), lexicographically over x, y, z (the
// order of a k-d tree that splits x, then y, then z, which a grid is).
std::vector<size_t> visibility_order(const std::vector<Brick> &bricks, const Volume &v, const hso_camera &c) {
    auto rank = [&](const Brick &b, int a) {
        const double lo = (b.first[a] - 0.5) * v.spacing[a], hi = (b.end[a] - 0.5) * v.spacing[a];
        if (c.projection == HSO_PROJECTION_ORTHOGRAPHIC) {
            const double f = double(c.target[a]) - c.position[a];
            return f > 0 ? lo : -hi;  // the slab that rays reach first has the smallest key
        }
        const double e = c.position[a];
        return e < lo ? lo - e : (e > hi ? e - hi : 0.0);
    };
    std::vector<size_t> order(bricks.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t p, size_t q) {
        for (int a = 0; a < 3; ++a) {
            const double rp = rank(bricks[p], a), rq = rank(bricks[q], a);
            if (rp != rq) return rp < rq;
        }
        return false;
    });
    return order;
}

struct Composite {
    std::vector<float> rgba;
    uint64_t lattice_points = 0, samples = 0;
};

// An engine with its transfer function set.
std::unique_ptr<Engine> ready_engine(const hso_engine_desc &desc, const Table &table) {
    auto e = std::make_unique<Engine>(desc);
    REQUIRE(e->status() == HSO_OK);
    set_table(*e, table);
    return e;
}

// One engine per brick.
std::vector<std::unique_ptr<Engine>> brick_engines(const Volume &v, const std::vector<Brick> &bricks, const Table &table) {
    std::vector<std::unique_ptr<Engine>> engines;
    for (const Brick &b : bricks) engines.push_back(ready_engine(brick_desc(v, b), table));
    return engines;
}

Composite render_bricks(const Volume &v, const std::vector<Brick> &bricks,
                        const std::vector<std::unique_ptr<Engine>> &engines, const hso_render_desc &rd,
                        uint32_t size = kSize) {
    Composite out;
    out.rgba.assign(size_t(size) * size * 4, 0.0f);
    for (size_t i : visibility_order(bricks, v, rd.camera)) {
        hso_render_stats s;
        const std::vector<float> img = render_f32(*engines[i], rd, size, size, &s);
        out.lattice_points += s.lattice_points;
        out.samples += s.samples;
        for (size_t p = 0; p < img.size(); p += 4) {
            const float keep = 1.0f - out.rgba[p + 3];
            for (int c = 0; c < 4; ++c) out.rgba[p + c] += keep * img[p + c];
        }
    }
    return out;
}

}  // namespace

TEST_CASE("bricks composited in visibility order equal the whole volume, and share its lattice exactly") {
    const Volume v = global_volume();
    const Table table = ramp_table(20, 235, 0.08f);
    const auto whole = ready_engine(engine_desc(v), table);
    struct Split {
        const char *name;
        std::array<std::vector<uint32_t>, 3> at;
    };
    const Split splits[] = {
        {"1 brick", {{{}, {}, {}}}},
        {"2 bricks along x", {{{18}, {}, {}}}},
        {"4 bricks along x", {{{9, 18, 27}, {}, {}}}},
        {"2 x 2 x 2", {{{18}, {14}, {11}}}},
        {"odd: 3 x 1 x 2", {{{5, 30}, {}, {7}}}},
    };
    float worst = 0.0f;
    for (const Split &sp : splits) {
        CAPTURE(std::string(sp.name));
        const std::vector<Brick> bricks = make_bricks(v, sp.at);
        const auto engines = brick_engines(v, bricks, table);
        for (bool ortho : {false, true})
            for (bool phong : {false, true}) {
                CAPTURE(ortho);
                CAPTURE(phong);
                hso_render_desc rd{};
                rd.camera = orbit(v, 35.0, 25.0, 1.5, ortho);
                rd.step = 0.5f;
                rd.termination_opacity = 1.0f;  // early termination is per brick (hso.h, BRICKS)
                rd.jitter = 1;
                rd.shading = phong ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
                hso_render_stats ws;
                const std::vector<float> want = render_f32(*whole, rd, kSize, kSize, &ws);
                const Composite got = render_bricks(v, bricks, engines, rd);
                CHECK(got.lattice_points == ws.lattice_points);
                CHECK(got.samples == ws.samples);
                const float diff = largest_difference(want, got.rgba);
                CHECK(diff <= 1e-5f);
                worst = std::fmax(worst, diff);
            }
    }
    MESSAGE("largest difference between the composited bricks and the whole volume: " << worst);
}

TEST_CASE("lattice points exactly on a seam belong to one brick") {
    // Orthographic along +-x, +-y and +-z without jitter: lattice points at -0.5 + k * step in
    // index units land exactly on the seams (voxel faces) for steps 0.5 and 1.
    const Volume v = global_volume();
    const Table table = ramp_table(20, 235, 0.08f);
    const auto whole = ready_engine(engine_desc(v), table);
    const std::vector<Brick> bricks = make_bricks(v, {{{9, 18, 27}, {14}, {11}}});
    const auto engines = brick_engines(v, bricks, table);
    double centre[3], size = 0.0;
    for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * (v.dims[a] - 1) * v.spacing[a];
        size = std::fmax(size, v.dims[a] * v.spacing[a]);
    }
    for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0})
            for (float step : {0.5f, 1.0f}) {
                CAPTURE(axis);
                CAPTURE(sign);
                CAPTURE(step);
                double eye[3] = {centre[0], centre[1], centre[2]}, up[3] = {0, 0, 0};
                eye[axis] -= sign * 3.0 * size;
                up[(axis + 1) % 3] = 1.0;
                hso_render_desc rd{};
                rd.camera = look(true, eye, centre, up, 1.2 * size);
                rd.step = step;
                rd.termination_opacity = 1.0f;
                hso_render_stats ws;
                const std::vector<float> want = render_f32(*whole, rd, kSize, kSize, &ws);
                const Composite got = render_bricks(v, bricks, engines, rd);
                CHECK(got.lattice_points == ws.lattice_points);
                CHECK(largest_difference(want, got.rgba) <= 1e-5f);
            }
}

TEST_CASE("a brick skips the pixels outside its footprint, never a ray that reaches it") {
    // A brick sets up only the rays of the 16 x 16 tiles that meet its footprint (the box's
    // projection, widened): 300 views of 32 x 32 pixels (tile edges every 16 pixels, so a
    // footprint drawn even a pixel too tight drops rays somewhere), from far and near (corners
    // behind the eye: no footprint), perspective and orthographic. The bricks still share out
    // the whole volume's lattice exactly, so no culled tile held a ray that reaches its brick.
    const Volume v = global_volume();
    const Table table = ramp_table(20, 235, 0.08f);
    const auto whole = ready_engine(engine_desc(v), table);
    const std::vector<Brick> bricks = make_bricks(v, {{{6, 18, 31}, {9, 20}, {11}}});
    const auto engines = brick_engines(v, bricks, table);
    constexpr uint32_t size = 32;
    for (int view = 0; view < 300; ++view) {
        const bool ortho = view % 3 == 2;
        const double distance = view % 4 == 0 ? 0.45 : (view % 4 == 1 ? 0.8 : 1.2 + 0.01 * view);
        CAPTURE(view);
        hso_render_desc rd{};
        rd.camera = orbit(v, 17.0 + 47.3 * view, -70.0 + 13.7 * (view % 11), distance, ortho);
        rd.step = 0.5f;
        rd.termination_opacity = 1.0f;
        rd.jitter = view % 2;
        hso_render_stats ws;
        const std::vector<float> want = render_f32(*whole, rd, size, size, &ws);
        const Composite got = render_bricks(v, bricks, engines, rd, size);
        CHECK(got.lattice_points == ws.lattice_points);
        CHECK(largest_difference(want, got.rgba) <= 1e-5f);
    }
}

TEST_CASE("every SIMD level renders a brick bit for bit alike") {
    // The SIMD levels set a brick's rays up in lanes (ray_lanes.h, brick_rays): the same lattice
    // share, the same local entry, so the same pixels and counters as the scalar set-up, with
    // jitter, clip planes and views along the seams.
    const Volume v = global_volume();
    const std::vector<Brick> bricks = make_bricks(v, {{{6, 18}, {14}, {11}}});
    const Table table = ramp_table(20, 235, 0.08f);
    for (int view = 0; view < 6; ++view) {
        CAPTURE(view);
        hso_render_desc rd{};
        rd.camera = orbit(v, 90.0 * view, view < 4 ? 0.0 : 89.0 - 178.0 * (view - 4), 1.3, view % 2 == 1);
        rd.step = view % 3 == 0 ? 1.0f : 0.5f;
        rd.termination_opacity = 1.0f;
        rd.jitter = view % 2 == 0;
        if (view == 2) {
            rd.clip_plane_count = 1;
            rd.clip_planes[0][0] = 1.0f;
            rd.clip_planes[0][3] = -12.0f;
        }
        for (const Brick &b : bricks) {
            std::vector<float> reference;
            hso_render_stats rs{};
            for (hso_simd level : available_simd_levels()) {
                CAPTURE(simd_level_name(level));
                hso_engine_desc d = brick_desc(v, b);
                d.simd = level;
                Engine e(d);
                REQUIRE(e.status() == HSO_OK);
                set_table(e, table);
                hso_render_stats s;
                const std::vector<float> img = render_f32(e, rd, kSize, kSize, &s);
                if (reference.empty()) {
                    reference = img;
                    rs = s;
                    continue;
                }
                CHECK(same_bits(reference, img));
                CHECK(s.lattice_points == rs.lattice_points);
                CHECK(s.rays_hit == rs.rays_hit);
                CHECK(s.samples == rs.samples);
            }
        }
    }
}

TEST_CASE("every accelerator equals none on every brick") {
    const Volume v = global_volume();
    const std::vector<Brick> bricks = make_bricks(v, {{{18}, {14}, {7}}});
    for (const Brick &b : bricks) {
        Engine e(brick_desc(v, b, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, band_table(0, 255, 150, 255, 0.7f));
        hso_render_desc rd{};
        rd.camera = orbit(v, 200.0, -30.0, 1.4, false);
        rd.step = 0.5f;
        rd.accelerator = HSO_ACCEL_NONE;
        hso_render_stats ns;
        const std::vector<float> none = render_f32(e, rd, kSize, kSize, &ns);
        CHECK(ns.lattice_points > 0);
        for (const Variant &var : accelerated_variants()) {
            CAPTURE(var.name());
            rd.accelerator = var.accel;
            rd.leap = var.leap;
            rd.resume = var.resume;
            hso_render_stats vs;
            CHECK(same_bits(none, render_f32(e, rd, kSize, kSize, &vs)));
            CHECK(vs.lattice_points == ns.lattice_points);
        }
    }
}

TEST_CASE("bricks the engine refuses, and renders a brick cannot do") {
    const Volume v = global_volume();
    const std::vector<Brick> bricks = make_bricks(v, {{{18}, {}, {}}});
    const Brick &low = bricks[0];
    auto status_of = [&](const hso_engine_desc &d) {
        hso_memory_requirements req;
        return hso_engine_memory_requirements(&d, &req);
    };
    CHECK(status_of(brick_desc(v, low)) == HSO_OK);
    struct Bad {
        const char *what;
        void (*edit)(hso_volume_desc &);
    };
    const Bad bad[] = {
        {"held voxels past the global volume", [](hso_volume_desc &d) { d.global_dims[0] = 19; }},
        {"owned voxels it does not hold", [](hso_volume_desc &d) { d.owned_end[0] = d.dims[0] + 1; }},
        {"no ghost layer beyond an inner face", [](hso_volume_desc &d) { d.owned_end[0] = d.dims[0]; }},
        {"owning nothing", [](hso_volume_desc &d) { d.owned_end[1] = d.owned_first[1]; }},
        {"a global dim of 0", [](hso_volume_desc &d) { d.global_dims[2] = 0; }},
        {"an offset past the owned voxels", [](hso_volume_desc &d) { d.brick_offset[1] = 1; }},
        // Issue 27: brick fields the engine would ignore (it would render the whole array).
        {"owned voxels with global_dims 0", [](hso_volume_desc &d) { d.global_dims[0] = d.global_dims[1] = d.global_dims[2] = 0; }},
        {"only an offset", [](hso_volume_desc &d) {
             std::fill(d.global_dims, d.global_dims + 3, 0u);
             std::fill(d.owned_first, d.owned_first + 3, 0u);
             std::fill(d.owned_end, d.owned_end + 3, 0u);
             d.brick_offset[2] = 3;
         }},
    };
    for (const Bad &b : bad) {
        CAPTURE(std::string(b.what));
        hso_engine_desc d = brick_desc(v, low);
        b.edit(d.volume);
        CHECK(status_of(d) == HSO_ERROR_INVALID_BRICK);
        CHECK(Engine(d).status() == HSO_ERROR_INVALID_BRICK);
    }
    Engine e(brick_desc(v, low));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(20, 235, 0.08f));
    hso_render_desc rd{};
    rd.mode = HSO_MODE_MIP;
    std::vector<float> px(16, 0.0f);
    hso_image image{px.data(), 2, 2, 0, HSO_FORMAT_RGBA32F};
    CHECK(hso_render(e.get(), &rd, &image, nullptr) == HSO_ERROR_INVALID_ARGUMENT);
    // The crop box is in global voxels: the far end of the volume is a valid box.
    rd.mode = HSO_MODE_COMPOSITE;
    rd.crop = 1;
    const uint32_t box[6] = {20, 36, 0, 28, 0, 22};
    std::copy(box, box + 6, rd.crop_box);
    hso_render_stats s;
    CHECK(hso_render(e.get(), &rd, &image, &s) == HSO_OK);
    CHECK(s.lattice_points == 0);  // the box lies wholly in the other brick
    CHECK(std::string(hso_status_string(HSO_ERROR_INVALID_BRICK)).find("brick") != std::string::npos);
}

// Issue 27: hso.h asks for two ghost layers with shading (its gradients read one voxel past the
// filter); a brick with one renders unshaded and refuses a shaded render, writing nothing.
TEST_CASE("a brick with one ghost layer renders, but not shaded") {
    const Volume v = global_volume();
    const Brick low = make_bricks(v, {{{18}, {}, {}}})[0];
    hso_engine_desc one = brick_desc(v, low);
    one.volume.owned_end[0] = one.volume.dims[0] - 1;  // one held layer past the owned voxels
    Engine e(one);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 150, 255, 0.7f));
    hso_render_desc rd{};
    rd.camera = orbit(v, 200.0, -30.0, 1.4, false);
    hso_render_stats s;
    CHECK(render_f32(e, rd, kSize, kSize, &s).size() == size_t(kSize) * kSize * 4);
    CHECK(s.lattice_points > 0);
    rd.shading = HSO_SHADING_PHONG;
    std::vector<float> px(size_t(kSize) * kSize * 4, -1.0f);
    hso_image image{px.data(), kSize, kSize, 0, HSO_FORMAT_RGBA32F};
    s.rays = 7;
    CHECK(hso_render(e.get(), &rd, &image, &s) == HSO_ERROR_INVALID_BRICK);
    CHECK(s.rays == 0);
    CHECK(std::all_of(px.begin(), px.end(), [](float p) { return p == -1.0f; }));
    // The same brick with its second layer shades.
    Engine two(brick_desc(v, low));
    REQUIRE(two.status() == HSO_OK);
    set_table(two, band_table(0, 255, 150, 255, 0.7f));
    CHECK(hso_render(two.get(), &rd, &image, &s) == HSO_OK);
}
