// A leap is conservative in float arithmetic, not only on paper: every lattice point a leap
// skips, with its position computed as the sampler computes it, lies in a cell the leap was
// entitled to skip (the octant it leapt over; for the distance map, a cell closer to the start
// than the map's distance). The images of the identity suites rarely put a lattice point within
// rounding distance of a face, so this suite goes looking for such points directly: random rays
// at large coordinates and short leaps, where the rounding of entry + dir * (k * step) is
// largest relative to the leap. It also checks that the octant search has teeth: without the
// margin (leap.h) it finds skipped points across the face.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "build/octree_build.h"
#include "traverse/traverse_distance_map.h"
#include "traverse/traverse_octree.h"

namespace {

struct Search {
    uint64_t leaps = 0, skipped = 0, escaped = 0;  // escaped: skipped points outside the region
};

// A random lattice point on a random ray in a dim^3 volume, positioned as the sampler does it.
struct LeapStart {
    hso::Ray ray{};
    float step = 0;
    hso::LeapRay lr{};
    int64_t k = 0;
    float p[3] = {0, 0, 0};
    int32_t c[3] = {0, 0, 0};
};

bool random_start(std::mt19937_64 &rng, int32_t dim, uint64_t trial, LeapStart *s) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    static const float steps[] = {0.5f, 1.0f, 0.25f, 0.1f, 0.3f, 1.7f};
    // Directions: random, and nearly along an axis (the rounding of the other components
    // matters most there).
    float d[3];
    for (float &c : d) c = 2.0f * unit(rng) - 1.0f;
    if (trial % 3 == 0) d[trial / 3 % 3] = trial % 2 ? 40.0f : -40.0f;
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int a = 0; a < 3; ++a) {
        s->ray.dir[a] = d[a] / len;
        s->ray.entry[a] = -0.5f + unit(rng) * float(dim);
    }
    s->step = steps[trial % 6];
    // The lattice ends where the ray leaves the box, as make_ray ends it (an octant on the
    // volume's side reaches to "far" and a leap there runs to the end of the lattice).
    double exit = INFINITY;
    for (int a = 0; a < 3; ++a)
        if (s->ray.dir[a] != 0.0f) {
            const double face = s->ray.dir[a] > 0.0f ? double(dim) - 0.5 : -0.5;
            exit = std::fmin(exit, (face - double(s->ray.entry[a])) / double(s->ray.dir[a]));
        }
    s->ray.count = int64_t(exit / double(s->step)) + 1;
    s->lr = hso::make_leap_ray(s->ray, s->step);
    s->k = int64_t(unit(rng) * float(s->ray.count));
    if (s->k >= s->ray.count) return false;
    hso::lattice_position(s->ray, s->k, s->step, s->p);
    for (int a = 0; a < 3; ++a) {
        if (!(s->p[a] >= -0.5f && s->p[a] <= float(dim) - 0.5f)) return false;
        s->c[a] = hso::cell_of(s->p[a], dim);
    }
    return true;
}

// Walks the points a leap of n from s skips; `outside(cell)` says a cell is outside the region.
template <class Outside>
void count_skipped(const LeapStart &s, int32_t dim, int64_t n, Outside outside, Search *out) {
    ++out->leaps;
    for (int64_t j = s.k + 1; j < s.k + n; ++j) {
        float q[3];
        hso::lattice_position(s.ray, j, s.step, q);
        const int32_t cq[3] = {hso::cell_of(q[0], dim), hso::cell_of(q[1], dim), hso::cell_of(q[2], dim)};
        ++out->skipped;
        if (outside(cq)) ++out->escaped;
    }
}

hso::RenderSetup setup(int32_t dim, float margin) {
    hso::RenderSetup rs{};
    rs.volume.dim[0] = rs.volume.dim[1] = rs.volume.dim[2] = dim;
    rs.margin = margin;
    return rs;
}

// Octree leaps over the octant (levels 1..6) that holds each random start.
template <bool Exact>
Search octant_search(int32_t dim, float margin, uint64_t trials, uint64_t seed) {
    const hso::RenderSetup rs = setup(dim, margin);
    uint16_t templates[7][64];  // levels 1..6
    std::mt19937_64 rng(seed);
    Search out;
    LeapStart s;
    for (uint64_t trial = 0; trial < trials; ++trial) {
        if (!random_start(rng, dim, trial, &s)) continue;
        const uint32_t level = 1 + uint32_t(trial % 6);
        const int32_t w = int32_t(hso::octant_width(level));
        int32_t first[3];
        for (int a = 0; a < 3; ++a) first[a] = (s.c[a] >> level) << level;
        uint16_t *dt = templates[level];  // the engine's distance template for this width
        for (int32_t i = 0; i < w; ++i) dt[i] = hso::template_distance(uint32_t(w), uint32_t(i));
        const hso::OctreeLevel lv{nullptr, {0, 0, 0}, dt};
        const float reach = hso::octant_reach<Exact>(rs, s.lr, lv, s.p, s.c, first, level);
        count_skipped(s, dim, hso::leap_points(s.lr, reach, s.k, s.ray.count), [&](const int32_t *cq) {
            for (int a = 0; a < 3; ++a)
                if (cq[a] < first[a] || cq[a] >= first[a] + w) return true;
            return false;
        }, &out);
    }
    return out;
}

// Distance-map leaps from a cell of random map value d (1..16): every skipped point must map to
// a cell whose centre is closer to the start cell's than d, which the map makes transparent.
Search ball_search(int32_t dim, float margin, uint64_t trials, uint64_t seed) {
    const hso::RenderSetup rs = setup(dim, margin);
    std::mt19937_64 rng(seed);
    Search out;
    LeapStart s;
    for (uint64_t trial = 0; trial < trials; ++trial) {
        if (!random_start(rng, dim, trial, &s)) continue;
        const uint8_t d = uint8_t(1 + rng() % 16);
        const float reach = hso::ball_reach(rs, s.p, s.c, d);
        if (!(reach > 0.0f)) continue;
        count_skipped(s, dim, hso::leap_points(s.lr, reach * s.lr.inv_length, s.k, s.ray.count),
                      [&](const int32_t *cq) {
                          int64_t d2 = 0;
                          for (int a = 0; a < 3; ++a) d2 += int64_t(cq[a] - s.c[a]) * (cq[a] - s.c[a]);
                          return d2 >= int64_t(d) * d;
                      }, &out);
    }
    return out;
}

}  // namespace

TEST_CASE("every lattice point an octree leap skips lies in the octant it leaps over") {
    for (int32_t dim : {256, 1000, 4096}) {
        const float margin = hso::leap_margin(uint32_t(dim));
        const Search exact = octant_search<true>(dim, margin, 400000, 11 + uint64_t(dim));
        const Search tmpl = octant_search<false>(dim, margin, 400000, 23 + uint64_t(dim));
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

TEST_CASE("every lattice point a distance-map leap skips maps to a cell the map vouches for") {
    for (int32_t dim : {256, 1000, 4096}) {
        const Search ball = ball_search(dim, hso::leap_margin(uint32_t(dim)), 200000, 37 + uint64_t(dim));
        MESSAGE("dim " << dim << ": " << ball.leaps << " leaps, " << ball.skipped << " points skipped, "
                       << ball.escaped << " outside");
        CHECK(ball.leaps > 100000);
        CHECK(ball.skipped > ball.leaps);
        CHECK(ball.escaped == 0);
    }
}

TEST_CASE("without the margin the same search finds skipped points across the face") {
    // The octant test above could pass by never coming near a face; this shows it does.
    const Search exact = octant_search<true>(4096, 0.0f, 400000, 11 + 4096);
    const Search ball = ball_search(4096, 0.0f, 200000, 37 + 4096);
    MESSAGE("dim 4096, margin 0: exact " << exact.leaps << " leaps, " << exact.escaped
                                         << " skipped points outside; distance map " << ball.leaps << " leaps, "
                                         << ball.escaped << " outside");
    CHECK(exact.escaped > 0);
}
