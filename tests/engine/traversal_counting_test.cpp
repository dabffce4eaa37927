// The paper's claim, checked by counting (its Fig. 1 against Fig. 4, and Fig. 7 against 8): for
// rays running along octant faces through empty space, the conventional octree's distance
// template says "0 to the boundary" and the ray crawls, while the half-skewed octant around the
// same point is centred there and lets it leap. So the half-skewed method needs fewer octant
// tests and fewer level shifts.
#include <doctest/doctest.h>

#include <string>

#include "support/test_support.h"

using namespace hso_test;

namespace {

// Empty 128^3 space with an opaque wall at the far end (x >= 120).
Volume wall_volume() {
    return make_volume(HSO_VOXEL_UINT8, 128, 128, 128, [](uint32_t x, uint32_t, uint32_t) { return x >= 120 ? 200 : 0; });
}

// Orthographic rays along +x on the plane y = face_y, z = 20 .. 100: every ray lies in an
// octant face at every level when face_y is a multiple of 64.
hso_camera rays_on_face(float face_y, float tilt = 0.0f) {
    hso_camera c{};
    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
    c.position[0] = -50.0f;
    c.target[0] = 60.0f;
    c.position[1] = face_y;
    c.target[1] = face_y + tilt * 110.0f;
    c.position[2] = c.target[2] = 60.0f;
    c.up[2] = 1.0f;
    c.view_height = 80.0f;
    return c;
}

hso_render_stats count(const Engine &e, const hso_camera &camera, hso_accelerator accel, hso_leap leap) {
    hso_render_desc rd{};
    rd.camera = camera;
    rd.accelerator = accel;
    rd.leap = leap;
    hso_render_stats s;
    render_f32(e, rd, 1, 64, &s);  // one column of rays stacked along z
    return s;
}

}  // namespace

TEST_CASE("rays along octant faces: half-skewed needs fewer visits and level shifts than the octree") {
    const Volume v = wall_volume();
    Engine e(engine_desc(v, 2, false, 6));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 100, 255, 1.0f));
    struct Case {
        const char *what;
        hso_camera camera;
    };
    for (const Case &c : {Case{"exactly on the y = 64 face", rays_on_face(64.0f)},
                          Case{"on the y = 32 face", rays_on_face(32.0f)},
                          Case{"almost parallel to the face (Fig. 7)", rays_on_face(64.0f, 1e-3f)}}) {
        CAPTURE(c.what);
        const hso_render_stats oct = count(e, c.camera, HSO_ACCEL_OCTREE, HSO_LEAP_TEMPLATE);
        const hso_render_stats hs = count(e, c.camera, HSO_ACCEL_HALF_SKEWED, HSO_LEAP_TEMPLATE);
        MESSAGE(std::string(c.what) << ": octree visits " << oct.node_visits << " shifts "
                       << oct.level_shifts_down + oct.level_shifts_up << " leaps " << oct.leaps
                       << " | half-skewed visits " << hs.node_visits << " shifts "
                       << hs.level_shifts_down + hs.level_shifts_up << " leaps " << hs.leaps);
        CHECK(hs.samples == oct.samples);
        CHECK(hs.node_visits < oct.node_visits);
        CHECK(hs.level_shifts_down + hs.level_shifts_up < oct.level_shifts_down + oct.level_shifts_up);
        CHECK(hs.leaps < oct.leaps);
    }
}

TEST_CASE("every ray loop is bounded: iterations per lattice point stay under the proven bound") {
    // Each loop iteration either leaps (>= 1 lattice point), samples (1 point), descends (at most
    // levels - 1 times per point) or climbs; so visits <= points * (2 * levels + 1) for C and
    // twice that with H. Check it on a worst case: voxel-by-voxel checkerboard (paper section 4).
    const Volume v = make_volume(HSO_VOXEL_UINT8, 64, 64, 64,
                                 [](uint32_t x, uint32_t y, uint32_t z) { return ((x + y + z) & 1) ? 255 : 0; });
    Engine e(engine_desc(v, 2, true, 6));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, band_table(0, 255, 250, 255, 0.01f));
    for (hso_accelerator a : {HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
        for (hso_resume r : {HSO_RESUME_TOP, HSO_RESUME_STAY, HSO_RESUME_UP_ONE, HSO_RESUME_CLIMB, HSO_RESUME_HIGHEST}) {
            CAPTURE(a);
            CAPTURE(r);
            hso_render_desc rd{};
            rd.camera = orbit(v, 33, 21, 1.5, false);
            rd.accelerator = a;
            rd.resume = r;
            hso_render_stats s;
            render_f32(e, rd, 32, 32, &s);
            const uint64_t levels = 6;
            CHECK(s.node_visits <= s.lattice_points * 2 * (2 * levels + 1));
            CHECK(s.level_shifts_down <= s.lattice_points * levels);
            CHECK(s.samples + s.skipped == s.lattice_points);
        }
    }
}

// hso.h's run lengths, counted: a ray's first run is complete at HSO_RUN_POINTS points, each
// later one at HSO_LONG_RUN_POINTS once the ray has some opacity (HSO_RUN_POINTS while it has
// none), and a terminated ray's traversal has looked exactly to the end of the run it terminated
// in. Orthographic rays along +x through a volume of one value, visible everywhere, so every ray
// has the same lattice points and the distance map (which adds visible points one at a time)
// makes runs of exactly those lengths, as does the octree (which adds what fits of an octant
// with no transparent leaf at a time). Every SIMD level the CPU has, one worker and two.
TEST_CASE("runs: the first holds HSO_RUN_POINTS points, later ones HSO_LONG_RUN_POINTS once the ray has opacity") {
    const Volume v = make_volume(HSO_VOXEL_UINT8, 128, 32, 32, [](uint32_t, uint32_t, uint32_t) { return 100; });
    hso_camera c = rays_on_face(16.0f);
    c.position[2] = c.target[2] = 16.0f;
    c.view_height = 24.0f;
    const uint64_t first = HSO_RUN_POINTS, later = HSO_LONG_RUN_POINTS;
    struct Case {
        const char *what;
        Table table;          // per unit length; step 0.5 makes 1 - (1 - alpha)^0.5 per point
        uint64_t terminates;  // the point a ray terminates at (1-based), 0: never
        bool opacity;         // whether rays composite any
    };
    const Case cases[] = {
        {"1e-4: no ray terminates", constant_table(1, 1, 1, 1e-4f), 0, true},
        {"0.2: rays terminate at their 42nd point, in their second run", constant_table(1, 1, 1, 0.2f), 42, true},
        {"0.9: rays terminate at their 4th point, in their first run", constant_table(1, 1, 1, 0.9f), 4, true},
        // Value 100 lies exactly on entry 100 (opacity 0), but its rows reach entry 101 (0.5): the
        // octant is visible and each sample transparent.
        {"visible octants of transparent samples: runs stay short", band_table(0, 255, 101, 255, 0.5f), 0, false},
    };
    for (hso_simd level : available_simd_levels()) {
        for (uint32_t workers : {1u, 2u}) {
            CAPTURE(level);
            CAPTURE(workers);
            hso_engine_desc d = engine_desc(v, workers, true);
            d.simd = level;
            Engine e(d);
            REQUIRE(e.status() == HSO_OK);
            for (const Case &k : cases) {
                CAPTURE(k.what);
                set_table(e, k.table);
                for (hso_accelerator accel : {HSO_ACCEL_DISTANCE_MAP, HSO_ACCEL_OCTREE}) {
                    CAPTURE(accel);
                    hso_render_desc rd{};
                    rd.camera = c;
                    rd.accelerator = accel;
                    hso_render_stats s;
                    const std::vector<float> image = render_f32(e, rd, 1, 8, &s);
                    REQUIRE(s.rays_hit == 8);
                    REQUIRE(s.lattice_points % s.rays_hit == 0);
                    const uint64_t points = s.lattice_points / s.rays_hit;  // up to the terminating one
                    CHECK(s.samples == s.lattice_points);
                    CHECK((image[3] > 0.0f) == k.opacity);
                    if (k.terminates == 0) {
                        REQUIRE(s.terminated == 0);
                        REQUIRE(points > first + 2 * later);  // a first run, two long ones and the rest
                        const uint64_t size = k.opacity ? later : first;
                        const uint64_t runs = 1 + (points - first + size - 1) / size;
                        if (accel == HSO_ACCEL_DISTANCE_MAP) {
                            CHECK(s.runs == s.rays_hit * runs);
                            CHECK(s.node_visits == s.lattice_points);
                        } else {
                            // HSO_RESUME_HIGHEST (the default): no leaf of the volume is
                            // transparent, so a step adds every point of its top-level octant
                            // (64 cells) the run has room for: the rule's lengths exactly, and one
                            // node visit per run plus one where each ray crosses into the second.
                            CHECK(s.runs == s.rays_hit * runs);
                            CHECK(s.node_visits == s.runs + s.rays_hit);
                        }
                        continue;
                    }
                    CHECK(s.terminated == s.rays_hit);
                    CHECK(points == k.terminates);
                    const bool in_first = k.terminates <= first;
                    CHECK(s.runs == s.rays_hit * (in_first ? 1 : 2));
                    // Every point up to the end of the run it terminated in was examined, none beyond.
                    if (accel == HSO_ACCEL_DISTANCE_MAP)
                        CHECK(s.node_visits == s.rays_hit * (in_first ? first : first + later));
                    else  // one step per run (the second run ends 40 cells in: no crossing)
                        CHECK(s.node_visits == s.rays_hit * (in_first ? 1 : 2));
                }
            }
        }
    }
}
