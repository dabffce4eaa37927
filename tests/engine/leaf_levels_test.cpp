// The leaves' levels (build/leaf_levels.h) against brute force: for every leaf of C, the level of
// the largest transparent octant of C holding it (testing each ancestor's node against the bin
// prefix), 0 where the leaf is not transparent; rebuilt, not stale, after each
// transfer-function change; and HSO_RESUME_HIGHEST, which reads them, skips exactly where the
// level-by-level traversal does (the same image and samples, one node visit per tested point).
#include <doctest/doctest.h>

#include <random>

#include "arena/engine.h"
#include "build/transfer_function.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

// Mismatches between the engine's level-1 bytes and the brute-force levels.
size_t wrong_leaves(const hso::Engine &e) {
    const hso::Layout &l = e.layout;
    const uint32_t *bins = e.at<const uint32_t>(l.tf_bin_prefix);
    const uint8_t *got = e.at<const uint8_t>(l.tf_leaf_levels);
    const hso::LevelGrid &leaves = l.conventional[1];
    size_t wrong = 0;
    for (uint32_t k = 0; k < leaves.n[2]; ++k)
        for (uint32_t j = 0; j < leaves.n[1]; ++j)
            for (uint32_t i = 0; i < leaves.n[0]; ++i) {
                uint32_t want = 0;
                bool nested = true;  // the transparent ancestors are levels 1 .. want, no gap
                for (uint32_t lv = 1; lv <= l.levels; ++lv) {
                    const hso::LevelGrid &g = l.conventional[lv];
                    const uint32_t s = lv - 1;
                    const hso::RangeNode n =
                        e.at<const hso::RangeNode>(g.offset)[hso::octant_linear(g.n, i >> s, j >> s, k >> s)];
                    if (!hso::range_transparent(bins, n)) continue;
                    if (want != lv - 1) nested = false;
                    want = lv;
                }
                CHECK(nested);
                wrong += got[hso::octant_linear(leaves.n, i, j, k)] != want;
            }
    for (int t = 0; t < 4; ++t) CHECK(got[l.conventional_nodes + uint64_t(t)] == 0);  // the gathers' tail
    return wrong;
}

}  // namespace

TEST_CASE("each leaf's byte is the level of its largest transparent octant, rebuilt on every transfer function") {
    std::mt19937 rng(29);
    // Odd sizes (partial octants on every side), sparse features in a flat background.
    const Volume v = make_volume(HSO_VOXEL_UINT16, 61, 37, 45, [&](uint32_t, uint32_t, uint32_t) -> int32_t {
        return rng() % 300 == 0 ? int32_t(rng() % 4000) : 100;
    });
    Engine engine(engine_desc(v, 2, false, 6));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    REQUIRE(e.layout.levels == 6);
    for (const Table &t : {ramp_table(150, 4000, 0.5f), band_table(0, 4000, 2000, 2100, 1.0f), ramp_table(0, 1, 0.5f),
                           band_table(0, 4000, 3999, 4000, 1.0f), constant_table(1, 1, 1, 0.3f)}) {
        set_table(engine, t);
        CHECK(wrong_leaves(e) == 0);
    }
}

TEST_CASE("highest: the same image and samples as one level up, one node visit per point it tests") {
    std::mt19937 rng(31);
    const Volume v = make_volume(HSO_VOXEL_UINT8, 70, 52, 44, [&](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const int dx = int(x) - 35, dy = int(y) - 26, dz = int(z) - 22;
        return dx * dx + dy * dy + dz * dz < 200 ? int32_t(150 + rng() % 100) : int32_t(rng() % 40);
    });
    Engine engine(engine_desc(v, 2, false, 6));
    REQUIRE(engine.status() == HSO_OK);
    set_table(engine, band_table(0, 255, 120, 255, 0.2f));
    for (bool ortho : {false, true}) {
        CAPTURE(ortho);
        hso_render_desc rd{};
        rd.camera = orbit(v, 33, 21, 1.5, ortho);
        rd.accelerator = HSO_ACCEL_OCTREE;
        rd.resume = HSO_RESUME_UP_ONE;
        hso_render_stats up{}, high{}, def{};
        const std::vector<float> a = render_f32(engine, rd, 48, 40, &up);
        rd.resume = HSO_RESUME_HIGHEST;
        const std::vector<float> b = render_f32(engine, rd, 48, 40, &high);
        rd.resume = HSO_RESUME_DEFAULT;
        const std::vector<float> c = render_f32(engine, rd, 48, 40, &def);
        CHECK(same_bits(a, b));
        CHECK(same_bits(a, c));
        CHECK(high.samples == up.samples);
        CHECK(high.skipped == up.skipped);
        CHECK(high.runs == up.runs);
        // The default is highest here: the same counters.
        CHECK(def.node_visits == high.node_visits);
        CHECK(def.level_shifts_down == high.level_shifts_down);
        // Where up-one tests level by level (and descends), highest reads once per point.
        CHECK(high.node_visits < up.node_visits);
        CHECK(high.node_visits >= high.leaps);
        CHECK(high.level_shifts_down >= high.level_shifts_up);
    }
    // Elsewhere highest is one level up: with the template leap, the counters are up-one's.
    hso_render_desc rd{};
    rd.camera = orbit(v, 33, 21, 1.5, false);
    rd.accelerator = HSO_ACCEL_OCTREE;
    rd.leap = HSO_LEAP_TEMPLATE;
    rd.resume = HSO_RESUME_UP_ONE;
    hso_render_stats up{}, high{};
    render_f32(engine, rd, 48, 40, &up);
    rd.resume = HSO_RESUME_HIGHEST;
    render_f32(engine, rd, 48, 40, &high);
    CHECK(high.node_visits == up.node_visits);
    CHECK(high.level_shifts_up == up.level_shifts_up);
}
