// The distance map against brute force: each cell holds 0 if its samples can be visible, else
// min(255, floor(D)) with D the exact Euclidean distance between its centre and the nearest
// such cell's centre; and it is rebuilt, not stale, after a transfer-function change.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "arena/engine.h"
#include "build/transfer_function.h"
#include "support/test_support.h"

using namespace hso_test;

namespace {

std::vector<uint8_t> brute_force_map(const Volume &v, const hso::Engine &e) {
    const uint32_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
    const uint32_t *bins = e.at<const uint32_t>(e.layout.tf_bin_prefix);
    std::vector<int> opaque;  // cell coordinates, packed
    std::vector<uint8_t> visible(size_t(nx) * ny * nz);
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                int32_t lo = INT32_MAX, hi = INT32_MIN;
                for (uint32_t c = 0; c < 8; ++c) {
                    const uint32_t vx = std::min(x + (c & 1), nx - 1), vy = std::min(y + ((c >> 1) & 1), ny - 1),
                                   vz = std::min(z + (c >> 2), nz - 1);
                    lo = std::min(lo, v.get(vx, vy, vz));
                    hi = std::max(hi, v.get(vx, vy, vz));
                }
                const bool see = !hso::range_transparent(bins, hso::RangeNode{e.quantizer.bin(lo), e.quantizer.bin(hi)});
                visible[x + nx * (y + size_t(ny) * z)] = see;
                if (see) opaque.insert(opaque.end(), {int(x), int(y), int(z)});
            }
    std::vector<uint8_t> map(visible.size());
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                const size_t i = x + nx * (y + size_t(ny) * z);
                if (visible[i]) continue;  // map[i] = 0
                int64_t best = INT64_MAX;
                for (size_t o = 0; o < opaque.size(); o += 3) {
                    const int64_t dx = opaque[o] - int(x), dy = opaque[o + 1] - int(y), dz = opaque[o + 2] - int(z);
                    best = std::min(best, dx * dx + dy * dy + dz * dz);
                }
                const double d = best == INT64_MAX ? 1e9 : std::sqrt(double(best));
                map[i] = uint8_t(std::min(255.0, std::floor(d + 1e-12)));
            }
    return map;
}

}  // namespace

TEST_CASE("the distance map is the exact Euclidean transform, rebuilt on every transfer function") {
    std::mt19937 rng(17);
    const Volume v = make_volume(HSO_VOXEL_UINT16, 29, 23, 31, [&](uint32_t, uint32_t, uint32_t) -> int32_t {
        return rng() % 400 == 0 ? int32_t(rng() % 4000) : 100;
    });
    Engine engine(engine_desc(v, 2, true));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    for (const Table &t : {ramp_table(150, 4000, 0.5f), band_table(0, 4000, 2000, 2100, 1.0f), ramp_table(0, 1, 0.5f),
                           band_table(0, 4000, 3999, 4000, 1.0f)}) {
        set_table(engine, t);
        const std::vector<uint8_t> want = brute_force_map(v, e);
        const uint8_t *got = e.at<const uint8_t>(e.layout.dm_map);
        size_t wrong = 0;
        for (size_t i = 0; i < want.size(); ++i) wrong += got[i] != want[i];
        CHECK(wrong == 0);
    }
}

TEST_CASE("an all-transparent volume maps to 255 everywhere, an all-visible one to 0") {
    const Volume v = make_volume(HSO_VOXEL_UINT8, 300, 3, 2, [](uint32_t, uint32_t, uint32_t) { return 7; });
    Engine engine(engine_desc(v, 2, true));
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    set_table(engine, band_table(0, 255, 100, 200, 1.0f));
    const uint8_t *map = e.at<const uint8_t>(e.layout.dm_map);
    size_t not_far = 0, not_zero = 0;
    for (size_t i = 0; i < 300 * 3 * 2; ++i) not_far += map[i] != 255;
    CHECK(not_far == 0);
    set_table(engine, ramp_table(0, 255, 0.5f));
    for (size_t i = 0; i < 300 * 3 * 2; ++i) not_zero += map[i] != 0;
    CHECK(not_zero == 0);
}

// An engine that keeps pre-integration holds its map beside the plain one, both built when the
// transfer function is set: a render reads the one for its classification and writes neither,
// whichever it asked for before.
TEST_CASE("with pre-integration both maps are built at the transfer function, and renders rebuild neither") {
    std::mt19937 rng(5);
    // A slab above the band (x < 6) beside a background below it, with a few voxels anywhere.
    const Volume v = make_volume(HSO_VOXEL_UINT16, 29, 23, 31, [&](uint32_t x, uint32_t, uint32_t) -> int32_t {
        const int32_t r = int32_t(rng() % 4000);
        return rng() % 300 == 0 ? r : x < 6 ? 3000 : 100;
    });
    hso_engine_desc d = engine_desc(v, 2, true);
    d.preintegration = 1;
    Engine engine(d);
    REQUIRE(engine.status() == HSO_OK);
    const hso::Engine &e = *reinterpret_cast<const hso::Engine *>(engine.get());
    REQUIRE(e.layout.dm_seg_map != 0);
    // Transparent below and above a band: pre-integration's map skips one interval only, so
    // the two maps differ.
    set_table(engine, band_table(0, 4000, 1000, 2000, 1.0f));
    const size_t cells = size_t(v.dims[0]) * v.dims[1] * v.dims[2];
    const uint8_t *plain = e.at<const uint8_t>(e.layout.dm_map), *segments = e.at<const uint8_t>(e.layout.dm_seg_map);
    const std::vector<uint8_t> plain_before(plain, plain + cells), segments_before(segments, segments + cells);
    CHECK(plain_before == brute_force_map(v, e));
    CHECK(plain_before != segments_before);
    hso_render_desc rd{};
    rd.camera = orbit(v, 30, 20, 1.5, false);
    rd.accelerator = HSO_ACCEL_DISTANCE_MAP;
    for (uint32_t preintegrate : {1u, 0u, 1u}) {
        rd.preintegrate = preintegrate;
        hso_render_stats stats;
        render_f32(engine, rd, 24, 24, &stats);
        CHECK(stats.samples > 0);
        CHECK(std::vector<uint8_t>(plain, plain + cells) == plain_before);
        CHECK(std::vector<uint8_t>(segments, segments + cells) == segments_before);
    }
}
