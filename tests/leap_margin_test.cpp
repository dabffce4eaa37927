// A leap is conservative in float arithmetic, not only on paper: every lattice point an octree
// leap skips, with its position computed as the sampler computes it, lies in a cell of the
// octant it leapt over. The images of the identity suites rarely put a lattice point within
// rounding distance of a face, so this suite goes looking for such points directly: random rays
// at large coordinates and short leaps, where the rounding of entry + dir * (k * step) is
// largest relative to the leap. It also checks that the search has teeth: without the margin
// (leap.h), the same search finds skipped points across the face.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "octree_build.h"
#include "traverse_octree.h"

namespace {

struct Search {
    uint64_t leaps = 0, skipped = 0, escaped = 0;  // escaped: skipped points outside the octant
};

// Leaps from random lattice points of random rays in a dim^3 volume; counts the skipped points
// whose cell (cell_of, as the sampler finds it) is outside the octant left behind.
template <bool Exact>
Search search(int32_t dim, float margin, uint64_t trials, uint64_t seed) {
    hso::RenderSetup rs{};
    rs.volume.dim[0] = rs.volume.dim[1] = rs.volume.dim[2] = dim;
    rs.margin = margin;
    uint16_t templates[7][64];  // levels 1..6
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const float steps[] = {0.5f, 1.0f, 0.25f, 0.1f, 0.3f, 1.7f};
    Search s;
    for (uint64_t trial = 0; trial < trials; ++trial) {
        hso::Ray ray{};
        // Directions: random, and nearly along an axis (the rounding of the other components
        // matters most there).
        float d[3];
        for (float &c : d) c = 2.0f * unit(rng) - 1.0f;
        if (trial % 3 == 0) d[trial / 3 % 3] = trial % 2 ? 40.0f : -40.0f;
        const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int a = 0; a < 3; ++a) {
            ray.dir[a] = d[a] / len;
            ray.entry[a] = -0.5f + unit(rng) * float(dim);
        }
        const float step = steps[trial % 6];
        // The lattice ends where the ray leaves the box, as make_ray ends it (an octant on the
        // volume's side reaches to "far" and a leap there runs to the end of the lattice).
        double exit = INFINITY;
        for (int a = 0; a < 3; ++a)
            if (ray.dir[a] != 0.0f) {
                const double face = ray.dir[a] > 0.0f ? double(dim) - 0.5 : -0.5;
                exit = std::fmin(exit, (face - double(ray.entry[a])) / double(ray.dir[a]));
            }
        ray.count = int64_t(exit / double(step)) + 1;
        const hso::LeapRay lr = hso::make_leap_ray(ray, step);
        const int64_t k = int64_t(unit(rng) * float(ray.count));
        if (k >= ray.count) continue;
        float p[3];
        hso::lattice_position(ray, k, step, p);
        int32_t c[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
            inside = inside && p[a] >= -0.5f && p[a] <= float(dim) - 0.5f;
            c[a] = hso::cell_of(p[a], dim);
        }
        if (!inside) continue;
        const uint32_t level = 1 + uint32_t(trial % 6);
        const uint32_t w = hso::octant_width(level);
        int32_t first[3];
        for (int a = 0; a < 3; ++a) first[a] = (c[a] >> level) << level;
        uint16_t *dt = templates[level];  // the engine's distance template for this width
        for (uint32_t i = 0; i < w; ++i) dt[i] = hso::template_distance(w, i);
        hso::OctreeLevel lv{nullptr, {0, 0, 0}, dt};
        const float reach = hso::octant_reach<Exact>(rs, lr, lv, p, c, first, level);
        const int64_t n = hso::leap_points(lr, reach, k, ray.count);
        ++s.leaps;
        for (int64_t j = k + 1; j < k + n; ++j) {
            float q[3];
            hso::lattice_position(ray, j, step, q);
            ++s.skipped;
            for (int a = 0; a < 3; ++a) {
                const int32_t cq = hso::cell_of(q[a], dim);
                if (cq < first[a] || cq >= first[a] + int32_t(w)) {
                    ++s.escaped;
                    break;
                }
            }
        }
    }
    return s;
}

}  // namespace

TEST_CASE("every lattice point an octree leap skips lies in the octant it leaps over") {
    for (int32_t dim : {256, 1000, 4096}) {
        const Search exact = search<true>(dim, hso::leap_margin(uint32_t(dim)), 400000, 11 + uint64_t(dim));
        const Search tmpl = search<false>(dim, hso::leap_margin(uint32_t(dim)), 400000, 23 + uint64_t(dim));
        MESSAGE("dim " << dim << ": exact " << exact.leaps << " leaps, " << exact.skipped << " points skipped, "
                       << exact.escaped << " outside; template " << tmpl.leaps << " leaps, " << tmpl.skipped
                       << " skipped, " << tmpl.escaped << " outside");
        CHECK(exact.leaps > 100000);
        CHECK(exact.skipped > exact.leaps);
        CHECK(exact.escaped == 0);
        CHECK(tmpl.skipped > tmpl.leaps / 2);
        CHECK(tmpl.escaped == 0);
    }
}

TEST_CASE("without the margin the same search finds skipped points across the face") {
    // The test above could pass by never coming near a face; this shows it does.
    const Search exact = search<true>(4096, 0.0f, 400000, 11 + 4096);
    MESSAGE("dim 4096, margin 0: exact " << exact.leaps << " leaps, " << exact.escaped << " skipped points outside");
    CHECK(exact.escaped > 0);
}
