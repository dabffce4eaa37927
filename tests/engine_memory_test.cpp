// The memory contract: exact requirements, nothing written on failure or beyond the required
// size, the voxels never written, and two engines side by side.
#include <doctest/doctest.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "support/test_support.h"

using namespace hso_test;

namespace {

Volume noise_volume(uint32_t nx, uint32_t ny, uint32_t nz, uint32_t seed = 1) {
    return make_volume(HSO_VOXEL_UINT8, nx, ny, nz, [seed](uint32_t x, uint32_t y, uint32_t z) {
        uint32_t h = (x * 73856093u) ^ (y * 19349663u) ^ (z * 83492791u) ^ seed;
        h ^= h >> 13;
        h *= 0x5bd1e995u;
        return int32_t((h >> 24) & 0xff) > 200 ? int32_t(h & 0xff) : 0;
    });
}

struct Block {
    std::vector<unsigned char> bytes;
    unsigned char *aligned;
    explicit Block(size_t size, size_t guard = 4096) : bytes(size + guard + 64, 0xA5) {
        aligned = bytes.data() + (64 - reinterpret_cast<uintptr_t>(bytes.data()) % 64) % 64;
    }
    bool untouched(size_t from, size_t to) const {
        for (size_t i = from; i < to; ++i)
            if (aligned[i] != 0xA5) return false;
        return true;
    }
};

}  // namespace

TEST_CASE("create succeeds with exactly the required size and fails cleanly with one byte less") {
    for (int with_dm = 0; with_dm < 2; ++with_dm) {
        CAPTURE(with_dm);
        const Volume v = noise_volume(37, 23, 19);
        const hso_engine_desc d = engine_desc(v, 2, with_dm == 1);
        hso_memory_requirements req;
        REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
        REQUIRE(req.alignment == 64);
        Block block(req.size);

        hso_engine *e = reinterpret_cast<hso_engine *>(&block);
        CHECK(hso_engine_create(&d, block.aligned, req.size - 1, &e) == HSO_ERROR_OUT_OF_MEMORY);
        CHECK(e == nullptr);
        CHECK(block.untouched(0, req.size + 4096));

        CHECK(hso_engine_create(&d, block.aligned + 1, req.size, &e) == HSO_ERROR_MISALIGNED);
        CHECK(block.untouched(0, req.size + 4096));

        const uint64_t voxel_sum = fnv1a(v.data(), v.bytes());
        REQUIRE(hso_engine_create(&d, block.aligned, req.size, &e) == HSO_OK);
        const Table t = ramp_table(0, 255, 0.3f);
        const hso_transfer_function_desc td = t.desc();
        REQUIRE(hso_engine_set_transfer_function(e, &td) == HSO_OK);
        hso_render_desc rd{};
        rd.accelerator = with_dm ? HSO_ACCEL_DISTANCE_MAP : HSO_ACCEL_HALF_SKEWED;
        std::vector<float> px(40 * 30 * 4);
        hso_image im{px.data(), 40, 30, 0, HSO_FORMAT_RGBA32F};
        REQUIRE(hso_render(e, &rd, &im, nullptr) == HSO_OK);
        hso_engine_destroy(e);
        CHECK(block.untouched(req.size, req.size + 4096));  // guard bytes past the required size
        CHECK(fnv1a(v.data(), v.bytes()) == voxel_sum);       // the voxels are read only
    }
}

TEST_CASE("memory requirements: the parts match the structures' sizes") {
    const Volume v = noise_volume(256, 256, 128);
    hso_engine_desc d = engine_desc(v);
    hso_memory_requirements plain, with_dm;
    REQUIRE(hso_engine_memory_requirements(&d, &plain) == HSO_OK);
    d.build_distance_map = 1;
    REQUIRE(hso_engine_memory_requirements(&d, &with_dm) == HSO_OK);
    // C: levels 1..6 of 2-byte nodes over 256x256x128 cells.
    uint64_t c = 0, h = 0;
    for (uint32_t l = 1; l <= 6; ++l) {
        const uint64_t n = uint64_t(256 >> l) * (256 >> l) * (128 >> l);
        c += n;
        if (l >= 2) h += n;
    }
    CHECK(plain.octree_bytes == 2 * c);               // levels packed: 2 bytes a node
    CHECK(plain.half_skewed_bytes == 2 * h);
    CHECK(plain.half_skewed_bytes * 8 <= plain.octree_bytes);  // the paper's 12.5%
    CHECK(plain.distance_map_bytes == 0);
    CHECK(with_dm.distance_map_bytes >= 3ull * 256 * 256 * 128);
    CHECK(with_dm.size > plain.size + 3ull * 256 * 256 * 128);
    CHECK(plain.size % 64 == 0);
}

TEST_CASE("two engines in one process render independently on two threads") {
    const Volume a = noise_volume(48, 40, 32, 7), b = noise_volume(33, 47, 29, 11);
    Engine ea(engine_desc(a)), eb(engine_desc(b));
    REQUIRE(ea.status() == HSO_OK);
    REQUIRE(eb.status() == HSO_OK);
    set_table(ea, ramp_table(0, 255, 0.2f));
    set_table(eb, ramp_table(0, 255, 0.4f));
    hso_render_desc ra{}, rb{};
    ra.camera = orbit(a, 30, 20, 1.5, false);
    rb.camera = orbit(b, 120, -40, 1.2, true);
    const std::vector<float> ref_a = render_f32(ea, ra, 64, 64), ref_b = render_f32(eb, rb, 64, 64);
    std::vector<float> out_a, out_b;
    std::thread ta([&] {
        for (int i = 0; i < 5; ++i) out_a = render_f32(ea, ra, 64, 64);
    });
    std::thread tb([&] {
        for (int i = 0; i < 5; ++i) out_b = render_f32(eb, rb, 64, 64);
    });
    ta.join();
    tb.join();
    CHECK(same_bits(out_a, ref_a));
    CHECK(same_bits(out_b, ref_b));
}

TEST_CASE("a call that overlaps another on the same engine is refused with HSO_ERROR_BUSY") {
    const Volume v = noise_volume(64, 64, 64, 5);
    Engine e(engine_desc(v, 1));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(0, 255, 0.05f));
    hso_render_desc rd{};
    rd.accelerator = HSO_ACCEL_NONE;
    rd.step = 0.1f;
    rd.termination_opacity = 1.0f;
    std::vector<float> px(128 * 128 * 4);
    hso_image im{px.data(), 128, 128, 0, HSO_FORMAT_RGBA32F};
    std::atomic<bool> done{false};
    hso_status long_status;
    std::thread slow([&] {
        // Our own small renders may hold the engine for an instant: retry until ours runs.
        do long_status = hso_render(e.get(), &rd, &im, nullptr);
        while (long_status == HSO_ERROR_BUSY);
        done = true;
    });
    // Tiny renders until one finds the long render running (it lasts far longer than one).
    bool saw_busy = false;
    std::vector<float> small(2 * 2 * 4);
    hso_image sm{small.data(), 2, 2, 0, HSO_FORMAT_RGBA32F};
    while (!done && !saw_busy) saw_busy = hso_render(e.get(), &rd, &sm, nullptr) == HSO_ERROR_BUSY;
    slow.join();
    CHECK(long_status == HSO_OK);
    CHECK(saw_busy);
}
