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
    // The transfer-function tables: the source and baked rows (12 floats an entry), the entry and
    // bin prefix counts, the 64 Kbit transparency table, and a byte per octant of C plus 4
    // (HSO_RESUME_HIGHEST's levels), each region padded to 64 bytes.
    const uint64_t entries = HSO_MAX_TRANSFER_FUNCTION_ENTRIES;
    const uint64_t tables = 48 * entries + 4 * (entries + 1) + 4 * 257 + 8192 + c + 4;
    CHECK(plain.transfer_function_bytes >= tables);
    CHECK(plain.transfer_function_bytes <= tables + 6 * 64);
    CHECK(plain.distance_map_bytes == 0);
    CHECK(with_dm.distance_map_bytes >= 3ull * 256 * 256 * 128);
    CHECK(with_dm.size > plain.size + 3ull * 256 * 256 * 128);
    CHECK(plain.size % 64 == 0);
    // Pre-integration keeps a map of its own: one more byte per cell.
    d.preintegration = 1;
    hso_memory_requirements both_maps;
    REQUIRE(hso_engine_memory_requirements(&d, &both_maps) == HSO_OK);
    CHECK(both_maps.distance_map_bytes >= with_dm.distance_map_bytes + 256ull * 256 * 128);
    CHECK(both_maps.distance_map_bytes <= with_dm.distance_map_bytes + 256ull * 256 * 128 + 64);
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

// ------------------------------------------------------------------------------------------
// Guard bands (issue 5): images with a row stride wider than a row, pixel buffers at odd
// addresses, and the bytes around the engine's block.
// ------------------------------------------------------------------------------------------

TEST_CASE("a row stride wider than the image: the bytes between rows and after the image are untouched") {
    const Volume v = noise_volume(29, 31, 23, 3);
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(0, 255, 0.4f));
    struct Shape {
        uint32_t width, height;
    };
    for (hso_pixel_format format : {HSO_FORMAT_RGBA8, HSO_FORMAT_RGBA32F})
        for (const Shape shape : {Shape{37, 23}, Shape{1, 17}, Shape{16, 1}, Shape{33, 16}})
            for (size_t pad : {size_t(4), size_t(12), size_t(4096)})
                for (hso_accelerator accel : {HSO_ACCEL_NONE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
                    CAPTURE(format);
                    CAPTURE(shape.width);
                    CAPTURE(shape.height);
                    CAPTURE(pad);
                    CAPTURE(accel);
                    const size_t px = format == HSO_FORMAT_RGBA32F ? 16 : 4;
                    const size_t tight = shape.width * px, stride = tight + pad;
                    const size_t guard = 256, bytes = stride * shape.height + guard;
                    // Offset 4 (float) or 1 (RGBA8 needs no alignment) from a 64-byte boundary,
                    // with guard bytes before the first row too.
                    const size_t lead = 64 + (format == HSO_FORMAT_RGBA32F ? 4 : 1);
                    std::vector<unsigned char> buffer(lead + bytes + 64, 0xA5);
                    unsigned char *base = buffer.data() + (64 - reinterpret_cast<uintptr_t>(buffer.data()) % 64) % 64;
                    unsigned char *pixels = base + lead;
                    hso_render_desc rd{};
                    rd.camera = orbit(v, 25, 35, 1.3, false);
                    rd.accelerator = accel;
                    hso_image im{pixels, shape.width, shape.height, stride, format};
                    hso_render_stats stats;
                    REQUIRE(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);
                    // The same image rendered tightly.
                    std::vector<unsigned char> ref(tight * shape.height + 64);
                    unsigned char *ref_px = ref.data() + (64 - reinterpret_cast<uintptr_t>(ref.data()) % 64) % 64;
                    hso_image tight_im{ref_px, shape.width, shape.height, 0, format};
                    REQUIRE(hso_render(e.get(), &rd, &tight_im, nullptr) == HSO_OK);
                    bool rows_equal = true, gaps_untouched = true, outside_untouched = true;
                    for (uint32_t y = 0; y < shape.height; ++y) {
                        rows_equal = rows_equal && std::memcmp(pixels + y * stride, ref_px + y * tight, tight) == 0;
                        for (size_t i = tight; i < stride; ++i) gaps_untouched = gaps_untouched && pixels[y * stride + i] == 0xA5;
                    }
                    for (unsigned char *p = buffer.data(); p < pixels; ++p) outside_untouched = outside_untouched && *p == 0xA5;
                    for (unsigned char *p = pixels + stride * shape.height; p < buffer.data() + buffer.size(); ++p)
                        outside_untouched = outside_untouched && *p == 0xA5;
                    CHECK(rows_equal);
                    CHECK(gaps_untouched);
                    CHECK(outside_untouched);
                    CHECK(stats.rays == uint64_t(shape.width) * shape.height);
                }
}

TEST_CASE("the widest and tallest images write exactly their pixels") {
    const Volume v = noise_volume(16, 16, 16, 9);
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(0, 255, 0.4f));
    for (const uint32_t wh : {0u, 1u}) {
        const uint32_t w = wh ? 1 : HSO_MAX_IMAGE_DIM, h = wh ? HSO_MAX_IMAGE_DIM : 1;
        CAPTURE(w);
        const size_t bytes = size_t(w) * h * 4;
        std::vector<unsigned char> buffer(bytes + 128, 0xA5);
        hso_image im{buffer.data() + 64, w, h, 0, HSO_FORMAT_RGBA8};
        hso_render_desc rd{};
        rd.camera = orbit(v, 10, 10, 1.2, true);
        REQUIRE(hso_render(e.get(), &rd, &im, nullptr) == HSO_OK);
        bool untouched = true;
        for (size_t i = 0; i < 64; ++i) untouched = untouched && buffer[i] == 0xA5 && buffer[64 + bytes + i] == 0xA5;
        CHECK(untouched);
    }
}

TEST_CASE("the engine writes nothing before its block or past the required size, and never the voxels") {
    // A strided volume: its padding bytes must stay as they are too.
    const uint32_t nx = 21, ny = 19, nz = 17;
    const size_t row = 2 * nx + 6, slice = row * ny + 10;
    std::vector<uint16_t> voxels(slice * nz / 2 + 8, 0xBEEF);
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x)
                voxels[(z * slice + y * row) / 2 + x] = uint16_t((x * 3000 + y * 1700 + z * 900) % 65536);
    const uint64_t before = fnv1a(voxels.data(), voxels.size() * 2);
    hso_engine_desc d{};
    d.volume.voxels = voxels.data();
    d.volume.type = HSO_VOXEL_UINT16;
    d.volume.dims[0] = nx;
    d.volume.dims[1] = ny;
    d.volume.dims[2] = nz;
    d.volume.row_stride = row;
    d.volume.slice_stride = slice;
    d.build_distance_map = 1;
    hso_memory_requirements req;
    REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
    std::vector<unsigned char> bytes(req.size + 3 * 4096, 0xA5);
    unsigned char *aligned = bytes.data() + 4096;
    aligned += (64 - reinterpret_cast<uintptr_t>(aligned) % 64) % 64;
    hso_engine *e = nullptr;
    REQUIRE(hso_engine_create(&d, aligned, req.size, &e) == HSO_OK);
    for (int round = 0; round < 2; ++round) {
        const Table t = round ? band_table(0, 65535, 20000, 50000, 0.8f) : ramp_table(0, 65535, 0.3f);
        const hso_transfer_function_desc td = t.desc();
        REQUIRE(hso_engine_set_transfer_function(e, &td) == HSO_OK);
        for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
            hso_render_desc rd{};
            rd.accelerator = a;
            rd.shading = HSO_SHADING_PHONG;
            std::vector<float> px(24 * 20 * 4);
            hso_image im{px.data(), 24, 20, 0, HSO_FORMAT_RGBA32F};
            REQUIRE(hso_render(e, &rd, &im, nullptr) == HSO_OK);
        }
        hso_engine_info info;
        REQUIRE(hso_engine_get_info(e, &info) == HSO_OK);
    }
    hso_engine_destroy(e);
    bool guard_before = true, guard_after = true;
    for (unsigned char *p = bytes.data(); p < aligned; ++p) guard_before = guard_before && *p == 0xA5;
    for (unsigned char *p = aligned + req.size; p < bytes.data() + bytes.size(); ++p) guard_after = guard_after && *p == 0xA5;
    CHECK(guard_before);
    CHECK(guard_after);
    CHECK(fnv1a(voxels.data(), voxels.size() * 2) == before);
}
