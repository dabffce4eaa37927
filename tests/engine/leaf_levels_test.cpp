// The leaves' levels (build/leaf_levels.h) against brute force: for every leaf of C, the level of
// the largest transparent octant of C holding it (testing each ancestor's node against the bin
// prefix, or for pre-integration's own bytes against the transparent intervals), or where the
// leaf is not transparent the level of the largest octant none of whose leaves is (from the
// leaves' own tests); rebuilt, not stale, after each transfer-function change; and
// HSO_RESUME_HIGHEST, which reads them, skips exactly where the level-by-level traversal does
// (the same image and samples, one node visit per tested point, two with pre-integration where
// the point is transparent).
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "arena/engine.h"
#include "build/transfer_function.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

// The transparent level a leaf's byte holds (0: the leaf is not transparent).
uint32_t transparent_level(uint8_t byte) { return byte >= hso::kTransparent ? byte & (hso::kTransparent - 1) : 0; }

// Mismatches between a table of level-1 bytes and brute force, `transparent` saying which nodes
// are: for a transparent leaf kTransparent | the level of its largest transparent ancestor; for
// the others the level of the largest ancestor none of whose leaves is transparent (1: itself).
template <class Transparent>
size_t wrong_leaves(const hso::Engine &e, const uint8_t *got, Transparent transparent) {
    const hso::Layout &l = e.layout;
    const hso::LevelGrid &leaves = l.conventional[1];
    auto node_at = [&](uint32_t lv, uint32_t i, uint32_t j, uint32_t k) {
        const hso::LevelGrid &g = l.conventional[lv];
        return e.at<const hso::RangeNode>(g.offset)[hso::octant_linear(g.n, i, j, k)];
    };
    // Per octant of every level, whether none of its leaves is transparent, from the leaves.
    std::vector<std::vector<uint8_t>> solid(l.levels + 1);
    for (uint32_t lv = 1; lv <= l.levels; ++lv) solid[lv].assign(l.conventional[lv].count, 1);
    for (uint32_t k = 0; k < leaves.n[2]; ++k)
        for (uint32_t j = 0; j < leaves.n[1]; ++j)
            for (uint32_t i = 0; i < leaves.n[0]; ++i)
                if (transparent(node_at(1, i, j, k)))
                    for (uint32_t lv = 1; lv <= l.levels; ++lv) {
                        const uint32_t s = lv - 1;
                        solid[lv][hso::octant_linear(l.conventional[lv].n, i >> s, j >> s, k >> s)] = 0;
                    }
    size_t wrong = 0;
    for (uint32_t k = 0; k < leaves.n[2]; ++k)
        for (uint32_t j = 0; j < leaves.n[1]; ++j)
            for (uint32_t i = 0; i < leaves.n[0]; ++i) {
                uint32_t want = 0, visible = 0;
                bool nested = true;  // the transparent (or solid) ancestors are levels 1 .. want, no gap
                for (uint32_t lv = 1; lv <= l.levels; ++lv) {
                    const uint32_t s = lv - 1;
                    if (transparent(node_at(lv, i >> s, j >> s, k >> s))) {
                        if (want != lv - 1) nested = false;
                        want = lv;
                    }
                    if (solid[lv][hso::octant_linear(l.conventional[lv].n, i >> s, j >> s, k >> s)]) {
                        if (visible != lv - 1) nested = false;
                        visible = lv;
                    }
                }
                CHECK(nested);
                CHECK((want == 0) == (visible > 0));  // a leaf is transparent or solid
                wrong += got[hso::octant_linear(leaves.n, i, j, k)] != (want > 0 ? hso::kTransparent | want : visible);
            }
    for (int t = 0; t < 4; ++t) CHECK(got[l.conventional_nodes + uint64_t(t)] == 0);  // the gathers' tail
    return wrong;
}

// Plain classification's bytes: transparent against the bin prefix.
size_t wrong_leaves(const hso::Engine &e) {
    const uint32_t *bins = e.at<const uint32_t>(e.layout.tf_bin_prefix);
    return wrong_leaves(e, e.at<const uint8_t>(e.layout.tf_leaf_levels),
                        [&](hso::RangeNode n) { return hso::range_transparent(bins, n); });
}

// Pre-integration's bytes: transparent where the node's values lie in one transparent interval.
size_t wrong_segment_leaves(const hso::Engine &e) {
    const int32_t *interval = e.at<const int32_t>(e.layout.seg_interval);
    return wrong_leaves(e, e.at<const uint8_t>(e.layout.seg_leaf_levels), [&](hso::RangeNode n) {
        return n.lo <= n.hi && interval[n.lo] >= 0 && interval[n.lo] == interval[n.hi];
    });
}

}  // namespace

TEST_CASE("each leaf's byte is the level of its largest transparent octant, rebuilt on every transfer function") {
    std::mt19937 rng(29);
    // Odd sizes (partial octants on every side), sparse features in a flat background.
    const Volume v = make_volume(HSO_VOXEL_UINT16, 61, 37, 45, [&](uint32_t, uint32_t, uint32_t) -> int32_t {
        return rng() % 300 == 0 ? int32_t(rng() % 4000) : 100;
    });
    hso_engine_desc d = engine_desc(v, 2, false, 6);
    d.preintegration = 1;  // pre-integration's own bytes too
    Engine engine(d);
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    REQUIRE(e.layout.levels == 6);
    for (const Table &t : {ramp_table(150, 4000, 0.5f), band_table(0, 4000, 2000, 2100, 1.0f), ramp_table(0, 1, 0.5f),
                           band_table(0, 4000, 3999, 4000, 1.0f), constant_table(1, 1, 1, 0.3f),
                           band_table(0, 4000, 90, 110, 1.0f)}) {
        set_table(engine, t);
        CHECK(wrong_leaves(e) == 0);
        CHECK(wrong_segment_leaves(e) == 0);
    }
}

TEST_CASE("highest: the same image and samples as one level up, one node visit per point it tests") {
    std::mt19937 rng(31);
    const Volume v = make_volume(HSO_VOXEL_UINT8, 70, 52, 44, [&](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const int dx = int(x) - 35, dy = int(y) - 26, dz = int(z) - 22;
        return dx * dx + dy * dy + dz * dz < 200 ? int32_t(150 + rng() % 100) : int32_t(rng() % 40);
    });
    hso_engine_desc d = engine_desc(v, 2, false, 6);
    d.preintegration = 1;
    Engine engine(d);
    REQUIRE(engine.status() == HSO_OK);
    set_table(engine, band_table(0, 255, 120, 255, 0.2f));
    for (int mode = 0; mode < 4; ++mode) {
        const bool ortho = mode & 1, preintegrate = mode >= 2;
        CAPTURE(ortho);
        CAPTURE(preintegrate);
        hso_render_desc rd{};
        rd.camera = orbit(v, 33, 21, 1.5, ortho);
        rd.accelerator = HSO_ACCEL_OCTREE;
        rd.preintegrate = preintegrate ? 1 : 0;
        rd.step = preintegrate ? 1.5f : 0.0f;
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
        // (Not the same runs: highest adds what fits of an octant without a transparent leaf in
        // one step, so a run ends where it is full, where up-one adds a leaf at a time and ends
        // one past it. traversal_counting_test pins highest's run lengths.)
        // The default is highest here: the same counters.
        CHECK(def.node_visits == high.node_visits);
        CHECK(def.level_shifts_down == high.level_shifts_down);
        // Where up-one tests level by level (and descends), highest reads once per point (and
        // with pre-integration the leaf's node where the point is transparent, for its interval).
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

// Where pre-integration's transparency is not plain classification's: float32 bins 0 and 255
// stand for the table's ends, so a NaN hole inside transparent values is its own interval, and
// an octant holding the hole and the values around it is transparent to plain classification
// but not to pre-integration (accel_identity_test, "float32 pre-integrated: NaN ...").
TEST_CASE("pre-integration's own bytes: an octant across two transparent intervals is not transparent") {
    const Volume v = make_float_volume(24, 20, 18, [](uint32_t x, uint32_t y, uint32_t z) -> float {
        const int dx = int(x) - 12, dy = int(y) - 10, dz = int(z) - 9;
        return dx * dx + dy * dy + dz * dz < 30 ? NAN : 0.9f;
    });
    hso_engine_desc d = engine_desc(v, 2, false, 4);
    d.preintegration = 1;
    Engine engine(d);
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    set_table(engine, band_table(0.0f, 1.0f, 0.4f, 0.6f, 0.8f));  // both the hole and 0.9 transparent
    CHECK(wrong_leaves(e) == 0);
    CHECK(wrong_segment_leaves(e) == 0);
    const uint8_t *plain = e.at<const uint8_t>(e.layout.tf_leaf_levels);
    const uint8_t *segments = e.at<const uint8_t>(e.layout.seg_leaf_levels);
    size_t plain_clear = 0, segment_clear = 0;
    for (uint64_t i = 0; i < e.layout.conventional[1].count; ++i) {
        plain_clear += transparent_level(plain[i]) > 0;
        segment_clear += transparent_level(segments[i]) > 0;
        // pre-integration's transparent octants are plain's too
        CHECK(transparent_level(segments[i]) <= transparent_level(plain[i]));
    }
    CHECK(plain_clear == e.layout.conventional[1].count);  // everything, hole included
    CHECK(segment_clear < plain_clear);                    // not the leaves across the hole's edge
    CHECK(segment_clear > 0);
}
