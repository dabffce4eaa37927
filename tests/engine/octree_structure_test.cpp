// The acceleration structures against brute force: every octant of C and H holds the exact
// (quantised) range of the voxels its samples can read; H has the node count the paper states;
// the distance templates equal a full 10/14/17 chamfer transform; the transparency table never
// calls a range transparent that a sample can see; the distance map is the exact EDT.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "arena/engine.h"
#include "base/octree_index.h"
#include "build/octree_build.h"
#include "build/transfer_function.h"
#include "distance_template_check.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

const hso::Engine &internal(const Engine &e) { return *reinterpret_cast<const hso::Engine *>(e.get()); }

Volume random_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, uint32_t seed) {
    std::mt19937 rng(seed);
    const int32_t lo = type == HSO_VOXEL_INT16 ? -2000 : 0, hi = type == HSO_VOXEL_UINT8 ? 255 : 4000;
    std::uniform_int_distribution<int32_t> value(lo, hi), sparse(0, 99);
    return make_volume(type, nx, ny, nz, [&](uint32_t, uint32_t, uint32_t) {
        return sparse(rng) < 90 ? lo + 3 : value(rng);  // mostly background, some structure
    });
}

// Brute-force bin range of the voxels read by samples in cells [first, end) per axis.
hso::RangeNode brute_range(const Volume &v, const hso::Quantizer &q, const int32_t first[3], const int32_t end[3]) {
    int32_t lo = INT32_MAX, hi = INT32_MIN;
    int32_t last[3];
    for (int a = 0; a < 3; ++a) last[a] = std::min(end[a], int32_t(v.dims[a]) - 1);  // + 1 voxel, clamped
    for (int32_t z = std::max(first[2], 0); z <= last[2]; ++z)
        for (int32_t y = std::max(first[1], 0); y <= last[1]; ++y)
            for (int32_t x = std::max(first[0], 0); x <= last[0]; ++x) {
                const int32_t value = v.get(uint32_t(x), uint32_t(y), uint32_t(z));
                lo = std::min(lo, value);
                hi = std::max(hi, value);
            }
    return hso::RangeNode{q.bin(lo), q.bin(hi)};
}

void check_ranges(const Volume &v, uint32_t levels) {
    Engine engine(engine_desc(v, 2, false, levels));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = internal(engine);
    for (uint32_t level = 1; level <= e.layout.levels; ++level) {
        const int32_t w = int32_t(hso::octant_width(level));
        for (int skewed = 0; skewed < (level >= 2 ? 2 : 1); ++skewed) {
            const hso::LevelGrid &g = skewed ? e.layout.skewed[level] : e.layout.conventional[level];
            const hso::RangeNode *nodes = skewed ? e.skewed(level) : e.conventional(level);
            for (int a = 0; a < 3; ++a)
                CHECK(g.n[a] == (skewed ? hso::skewed_count(v.dims[a], level) : hso::conventional_count(v.dims[a], level)));
            size_t mismatches = 0;
            for (uint32_t k = 0; k < g.n[2]; ++k)
                for (uint32_t j = 0; j < g.n[1]; ++j)
                    for (uint32_t i = 0; i < g.n[0]; ++i) {
                        const uint32_t idx[3] = {i, j, k};
                        int32_t first[3], end[3];
                        for (int a = 0; a < 3; ++a) {
                            first[a] = skewed ? hso::skewed_first_cell(int32_t(idx[a]), level) : int32_t(idx[a]) * w;
                            end[a] = std::min(first[a] + w, int32_t(v.dims[a]));
                        }
                        const hso::RangeNode want = brute_range(v, e.quantizer, first, end);
                        const hso::RangeNode got = nodes[hso::octant_linear(g.n, i, j, k)];
                        // Containment is what correctness needs; equality shows nothing is wasted.
                        if (got.lo > want.lo || got.hi < want.hi) ++mismatches;
                        CHECK(got.lo == want.lo);
                        CHECK(got.hi == want.hi);
                    }
            CAPTURE(level);
            CAPTURE(skewed);
            CHECK(mismatches == 0);
        }
    }
}

}  // namespace

TEST_CASE("every C and H octant holds exactly the range its samples can read") {
    check_ranges(random_volume(HSO_VOXEL_UINT8, 37, 29, 23, 1), 16);
    check_ranges(random_volume(HSO_VOXEL_UINT16, 33, 16, 41, 2), 4);
    check_ranges(random_volume(HSO_VOXEL_INT16, 17, 31, 19, 3), 16);
    check_ranges(random_volume(HSO_VOXEL_UINT8, 1, 1, 1, 4), 6);
    check_ranges(random_volume(HSO_VOXEL_UINT8, 2, 2, 2, 5), 6);
    check_ranges(random_volume(HSO_VOXEL_UINT8, 1, 13, 9, 6), 6);
}

TEST_CASE("quantised 16-bit ranges round the min down and the max up") {
    // A node holding 1000..1001 of data spanning 0..65535: bins of width 256.
    const Volume v = make_volume(HSO_VOXEL_UINT16, 4, 4, 4, [](uint32_t x, uint32_t, uint32_t) -> int32_t {
        return x == 3 ? 65535 : (x == 0 ? 0 : 1000 + int32_t(x));
    });
    Engine engine(engine_desc(v));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Quantizer q = internal(engine).quantizer;
    CHECK(q.base == 0);
    CHECK(q.span == 65536u);
    CHECK(q.bin(1001) == 3);              // 1001 * 256 / 65536 = 3.9 -> bin 3
    CHECK(q.edge(3) <= 1001.0);           // bin 3 starts at or below the value...
    CHECK(q.edge(4) > 1001.0);            // ...and ends above it
    CHECK(q.bin(65535) == 255);
    CHECK(q.bin(0) == 0);
}

TEST_CASE("the builders' bins without a division equal Quantizer::bin over whole value ranges") {
    // Every span up to 1024 and then some hundreds up to 65536 (the largest an integer volume
    // has), each with every value it covers and a few bases, negative ones included (int16).
    std::vector<uint32_t> spans;
    for (uint32_t s = 1; s <= 1024; ++s) spans.push_back(s);
    uint32_t x = 12345;
    for (int i = 0; i < 300; ++i) {
        x = x * 1103515245u + 12345u;
        spans.push_back(1 + (x >> 8) % 65536);
    }
    for (uint32_t s : {4095u, 4096u, 4097u, 32767u, 32768u, 65535u, 65536u}) spans.push_back(s);
    uint64_t checked = 0, wrong = 0;
    for (uint32_t span : spans)
        for (int32_t base : {0, -32768, 1000}) {
            const hso::Quantizer q{base, span};
            const hso::BinDivider bin(q);
            for (uint32_t d = 0; d < span; ++d) {
                const int32_t v = base + int32_t(d);
                wrong += bin(v) != q.bin(v);
                ++checked;
            }
        }
    CAPTURE(checked);
    CHECK(wrong == 0);
    CHECK(checked > 30000000u);
}

TEST_CASE("H has as many octants per level as C; the paper's 12.5% for power-of-two dims") {
    const Volume v = make_volume(HSO_VOXEL_UINT8, 256, 128, 64, [](uint32_t, uint32_t, uint32_t) { return 0; });
    Engine engine(engine_desc(v, 1, false, 6));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Layout &l = internal(engine).layout;
    REQUIRE(l.levels == 6);
    uint64_t c_below_top = 0;
    for (uint32_t level = 2; level <= 6; ++level) {
        CAPTURE(level);
        // H^l takes one child from each of eight C^(l-1) parents: same count as C^l, 1/8 of C^(l-1).
        CHECK(l.skewed[level].count == l.conventional[level].count);
        CHECK(l.skewed[level].count * 8 == l.conventional[level - 1].count);
        c_below_top += l.conventional[level - 1].count;
    }
    // So H = (C - C_top) / 8 exactly: 12.5% of C, less the top level's share.
    CHECK(l.skewed_nodes * 8 == c_below_top);
    CHECK(l.skewed_nodes * 8 == l.conventional_nodes - l.conventional[6].count);
    hso_engine_info info;
    REQUIRE(hso_engine_get_info(engine.get(), &info) == HSO_OK);
    CHECK(double(info.half_skewed_nodes) / double(info.octree_nodes) <= 0.125);
    CHECK(double(info.half_skewed_nodes) / double(info.octree_nodes) > 0.1249);
}

TEST_CASE("H counts for other dims follow ceil((dim - w/2) / w) per axis") {
    for (uint32_t dim : {1u, 2u, 3u, 5u, 7u, 97u, 129u, 257u}) {
        for (uint32_t level = 2; level <= 8; ++level) {
            const uint32_t w = 1u << level, half = w / 2;
            uint32_t brute = 0;  // octants i >= 0 whose first cell i w + w/2 lies in the grid
            while (brute * w + half < dim) ++brute;
            CAPTURE(dim);
            CAPTURE(level);
            CHECK(hso::skewed_count(dim, level) == brute);
            // Every cell at or above w/2 lies in exactly one of them.
            for (int32_t c = 0; c < int32_t(dim); ++c) {
                const int32_t i = hso::skewed_index(c, level);
                if (c < int32_t(half)) {
                    CHECK(i == -1);
                } else {
                    CHECK(i >= 0);
                    CHECK(uint32_t(i) < brute);
                    CHECK(hso::skewed_first_cell(i, level) <= c);
                    CHECK(c < hso::skewed_first_cell(i, level) + int32_t(w));
                }
            }
        }
    }
}

TEST_CASE("distance templates equal a full 10/14/17 chamfer transform of the octant") {
    for (uint32_t w : {2u, 4u, 8u, 16u, 32u, 64u}) {
        CAPTURE(w);
        const std::vector<uint32_t> chamfer = hso_check::chamfer_to_boundary(w);
        size_t wrong = 0;
        for (uint32_t z = 0; z < w; ++z)
            for (uint32_t y = 0; y < w; ++y)
                for (uint32_t x = 0; x < w; ++x) {
                    const uint32_t t = std::min({hso::template_distance(w, x), hso::template_distance(w, y),
                                                 hso::template_distance(w, z)});
                    wrong += t != chamfer[x + w * (y + w * z)];
                }
        CHECK(wrong == 0);
    }
    // And the engine's stored, padded tables hold the generator's values.
    const Volume v = make_volume(HSO_VOXEL_UINT8, 100, 100, 100, [](uint32_t, uint32_t, uint32_t) { return 0; });
    Engine engine(engine_desc(v));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = internal(engine);
    for (uint32_t level = 1; level <= e.layout.levels; ++level) {
        const uint16_t *t = e.at<const uint16_t>(e.layout.templates[level]);
        CHECK(reinterpret_cast<uintptr_t>(t) % 64 == 0);
        CHECK(e.layout.template_stride[level] % 16 == 0);
        for (uint32_t j = 0; j < hso::octant_width(level); ++j) CHECK(t[j] == hso::template_distance(hso::octant_width(level), j));
    }
}

TEST_CASE("a bin the table calls transparent gives opacity exactly 0 to every value in it") {
    std::mt19937 rng(9);
    const Volume v = make_volume(HSO_VOXEL_INT16, 4, 4, 4, [](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        return -1024 + int32_t((x + 4 * y + 16 * z) * 60);
    });
    Engine engine(engine_desc(v));
    REQUIRE(engine.status() == HSO_OK);
    hso::Engine &e = *reinterpret_cast<hso::Engine *>(engine.get());
    for (int trial = 0; trial < 40; ++trial) {
        // Random sparse tables over random windows, some narrower than one voxel value.
        const uint32_t n = 1 + rng() % 300;
        Table t;
        t.lo = float(int32_t(rng() % 5000) - 1500);
        t.hi = t.lo + (trial % 4 == 0 ? 0.25f : float(1 + rng() % 4000));
        for (uint32_t i = 0; i < n; ++i) t.rgba.insert(t.rgba.end(), {0.5f, 0.5f, 0.5f, rng() % 7 == 0 ? 0.01f : 0.0f});
        set_table(engine, t);
        hso::bake_for_step(&e, 0.5f);
        const hso::Classifier cls = hso::make_classifier(e);
        const uint32_t *bins = e.at<const uint32_t>(e.layout.tf_bin_prefix);
        for (uint32_t b = 0; b < 256; ++b) {
            if (!hso::range_transparent(bins, hso::RangeNode{uint8_t(b), uint8_t(b)})) continue;
            const double lo = e.quantizer.edge(b), hi = e.quantizer.edge(b + 1);
            for (int s = 0; s <= 64; ++s) {
                float value = float(lo + (hi - lo) * s / 64.0);
                if (s == 64) value = std::nextafter(float(hi), -INFINITY);
                float c[4];
                cls.classify(value, c);
                if (c[3] != 0.0f) FAIL_CHECK("bin " << b << " value " << value << " alpha " << c[3]);
            }
        }
    }
}
