// Buffers that overlap, and a block that already holds an engine: refused with
// HSO_ERROR_OVERLAP / HSO_ERROR_BLOCK_IN_USE before anything is written. Without these checks
// the octree build overwrites voxels it is reading, a render into the block overwrites the
// engine under its workers, and a second create over a live engine resets the job system its
// worker waits in (a hang).
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "support/test_support.h"

using namespace hso_test;

namespace {

constexpr uint32_t kN = 12;

// One arena holding an engine block and, at a chosen offset, the voxels (kN^3 uint8). One
// worker by default: a second worker thread waits in the job system's condition variable, which
// lives in the block, so the block's bytes may change at any moment while such an engine lives
// (not by the calls under test), and "nothing written" could not be checked byte for byte.
struct Arena {
    uint32_t workers;
    std::vector<unsigned char> raw;
    unsigned char *base;
    size_t required;  // for this worker count

    explicit Arena(size_t extra, uint32_t worker_count = 1) : workers(worker_count) {
        hso_engine_desc d = desc(&d);  // the query does not read the voxels
        hso_memory_requirements req;
        REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
        required = req.size;
        raw.assign(128 + required + extra + 64, 0x3C);  // 128 bytes before the block: images there
        base = raw.data() + 128 + (64 - reinterpret_cast<uintptr_t>(raw.data()) % 64) % 64;
    }
    hso_engine_desc desc(const void *voxels) const {
        hso_engine_desc d{};
        d.volume.voxels = voxels;
        d.volume.dims[0] = d.volume.dims[1] = d.volume.dims[2] = kN;
        d.worker_count = workers;
        d.simd = test_simd_level();
        return d;
    }
    hso_engine_desc desc_with_voxels_at(size_t offset) {
        unsigned char *voxels = base + offset;
        for (size_t i = 0; i < size_t(kN) * kN * kN; ++i) voxels[i] = uint8_t(i * 7);
        return desc(voxels);
    }
};

bool all_equal(const unsigned char *p, size_t n, unsigned char v) {
    for (size_t i = 0; i < n; ++i)
        if (p[i] != v) return false;
    return true;
}

hso_status render_into(hso_engine *e, void *pixels, uint32_t w, uint32_t h, hso_pixel_format f) {
    hso_render_desc rd{};
    hso_image im{pixels, w, h, 0, f};
    return hso_render(e, &rd, &im, nullptr);
}

}  // namespace

TEST_CASE("an engine block over the voxels is refused and nothing is written") {
    const size_t voxels = size_t(kN) * kN * kN;
    Arena a(voxels + 64);
    // Voxels starting inside the block, at its very end byte, and ending on its first byte.
    for (size_t offset : {size_t(0), size_t(64), a.required / 2, a.required - 1}) {
        CAPTURE(offset);
        hso_engine_desc d = a.desc_with_voxels_at(offset);
        std::vector<unsigned char> before(a.base, a.base + a.required + voxels);
        hso_engine *e = reinterpret_cast<hso_engine *>(&d);
        CHECK(hso_engine_create(&d, a.base, a.required, &e) == HSO_ERROR_OVERLAP);
        CHECK(e == nullptr);
        CHECK(std::equal(before.begin(), before.end(), a.base));
    }
    // Voxels right after the block's last byte: fine.
    {
        Arena b(voxels + 128);
        hso_engine_desc d = b.desc_with_voxels_at(b.required);
        hso_engine *e = nullptr;
        REQUIRE(hso_engine_create(&d, b.base, b.required, &e) == HSO_OK);
        hso_engine_destroy(e);
    }
    {   // a strided volume: the padding between rows belongs to the caller's array too
        hso_engine_desc d{};
        d.volume.dims[0] = d.volume.dims[1] = d.volume.dims[2] = kN;
        d.volume.row_stride = 32;
        d.volume.voxels = &d;  // not read by the query
        d.simd = test_simd_level();
        hso_memory_requirements req;
        REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
        const size_t end = size_t(kN - 1) * 32 * kN + size_t(kN - 1) * 32 + kN;  // one past the last voxel
        const size_t after = (end + 63) / 64 * 64;
        std::vector<unsigned char> raw(64 + after + req.size, 0);  // room for a block after the voxels
        unsigned char *voxels = raw.data() + (64 - reinterpret_cast<uintptr_t>(raw.data()) % 64) % 64;
        d.volume.voxels = voxels;
        hso_engine *e = nullptr;
        // 64 bytes in: inside the first slice's padding, before the last voxel.
        CHECK(hso_engine_create(&d, voxels + 64, req.size, &e) == HSO_ERROR_OVERLAP);
        REQUIRE(hso_engine_create(&d, voxels + after, req.size, &e) == HSO_OK);
        hso_engine_destroy(e);
    }
}

TEST_CASE("an image over the engine's block or over the voxels is refused and nothing is written") {
    Arena a(4096 + size_t(kN) * kN * kN);
    hso_engine_desc d = a.desc_with_voxels_at(a.required + 2048);
    hso_engine *e = nullptr;
    REQUIRE(hso_engine_create(&d, a.base, a.required, &e) == HSO_OK);
    const Table t = ramp_table(0, 255, 0.2f);
    const hso_transfer_function_desc td = t.desc();
    REQUIRE(hso_engine_set_transfer_function(e, &td) == HSO_OK);
    std::vector<unsigned char> block(a.base, a.base + a.required);
    const std::vector<unsigned char> voxels(a.base + a.required + 2048, a.base + a.required + 2048 + kN * kN * kN);

    unsigned char *pixels_in_block[] = {a.base, a.base + a.required / 2, a.base + a.required - 4};
    for (unsigned char *p : pixels_in_block) {
        CHECK(render_into(e, p, 4, 4, HSO_FORMAT_RGBA8) == HSO_ERROR_OVERLAP);
        CHECK(render_into(e, p, 2, 2, HSO_FORMAT_RGBA32F) == HSO_ERROR_OVERLAP);
    }
    // An image just before the block whose last row reaches its first byte (a 16 x 1 RGBA8 row
    // ending one byte too far), and one over the voxels.
    CHECK(render_into(e, a.base - 63, 16, 1, HSO_FORMAT_RGBA8) == HSO_ERROR_OVERLAP);
    CHECK(render_into(e, a.base + a.required + 2048 + 100, 4, 4, HSO_FORMAT_RGBA8) == HSO_ERROR_OVERLAP);
    CHECK(render_into(e, a.base + a.required + 2048 - 60, 4, 4, HSO_FORMAT_RGBA8) == HSO_ERROR_OVERLAP);
    CHECK(std::equal(block.begin(), block.end(), a.base));
    CHECK(std::equal(voxels.begin(), voxels.end(), a.base + a.required + 2048));
    // Between the block and the voxels, touching neither: rendered.
    CHECK(all_equal(a.base + a.required, 2048, 0x3C));
    CHECK(render_into(e, a.base + a.required, 16, 8, HSO_FORMAT_RGBA32F) == HSO_OK);
    CHECK(!all_equal(a.base + a.required, 2048, 0x3C));
    // A transfer-function table inside the block.
    hso_transfer_function_desc inside = td;
    inside.rgba = reinterpret_cast<const float *>(a.base + a.required - 64);
    inside.entry_count = 4;
    block.assign(a.base, a.base + a.required);
    CHECK(hso_engine_set_transfer_function(e, &inside) == HSO_ERROR_OVERLAP);
    CHECK(std::equal(block.begin(), block.end(), a.base));
    hso_engine_destroy(e);
}

TEST_CASE("create on a block that holds a live engine is refused; after destroy the block is free") {
    // With one worker the block must be left byte for byte; with two (the case that hung: the
    // new engine's job system laid over the one the first engine's worker waits in) the worker's
    // condition variable may change the block by itself, so there the first engine must simply
    // go on working and destroy cleanly.
    for (uint32_t workers : {1u, 2u}) {
        CAPTURE(workers);
        Arena a(4096 + size_t(kN) * kN * kN, workers);
        hso_engine_desc d = a.desc_with_voxels_at(a.required + 64);
        hso_engine *first = nullptr;
        REQUIRE(hso_engine_create(&d, a.base, a.required, &first) == HSO_OK);
        const Table t = ramp_table(0, 255, 0.2f);
        const hso_transfer_function_desc td = t.desc();
        REQUIRE(hso_engine_set_transfer_function(first, &td) == HSO_OK);
        std::vector<float> before(8 * 8 * 4), after(8 * 8 * 4);
        REQUIRE(render_into(first, before.data(), 8, 8, HSO_FORMAT_RGBA32F) == HSO_OK);

        const std::vector<unsigned char> block(a.base, a.base + a.required);
        hso_engine *second = first;
        CHECK(hso_engine_create(&d, a.base, a.required, &second) == HSO_ERROR_BLOCK_IN_USE);
        CHECK(second == nullptr);
        if (workers == 1) CHECK(std::equal(block.begin(), block.end(), a.base));
        // The first engine is untouched and still works.
        REQUIRE(render_into(first, after.data(), 8, 8, HSO_FORMAT_RGBA32F) == HSO_OK);
        CHECK(same_bits(before, after));
        hso_engine_destroy(first);
        REQUIRE(hso_engine_create(&d, a.base, a.required, &second) == HSO_OK);
        hso_engine_destroy(second);
    }
}
