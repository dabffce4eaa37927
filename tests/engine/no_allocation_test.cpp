// hso_render allocates nothing: this program replaces malloc, calloc, realloc, free and the C++
// new/delete family with counting versions, then renders a real volume with every accelerator
// and checks the count did not move. (Not built under sanitizers, which own the allocator.)
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "support/test_support.h"

extern "C" void *__libc_malloc(size_t);
extern "C" void *__libc_calloc(size_t, size_t);
extern "C" void *__libc_realloc(void *, size_t);
extern "C" void __libc_free(void *);

static std::atomic<uint64_t> g_allocations{0};

extern "C" void *malloc(size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_malloc(n);
}
extern "C" void *calloc(size_t n, size_t s) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_calloc(n, s);
}
extern "C" void *realloc(void *p, size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_realloc(p, n);
}
extern "C" void free(void *p) {
    if (p) g_allocations.fetch_add(1, std::memory_order_relaxed);
    __libc_free(p);
}
void *operator new(size_t n) {
    void *p = malloc(n ? n : 1);
    if (!p) throw std::bad_alloc();
    return p;
}
void *operator new[](size_t n) { return operator new(n); }
void operator delete(void *p) noexcept { free(p); }
void operator delete[](void *p) noexcept { free(p); }
void operator delete(void *p, size_t) noexcept { free(p); }
void operator delete[](void *p, size_t) noexcept { free(p); }

using namespace hso_test;

TEST_CASE("the counting allocator sees allocations (the test can fail)") {
    const uint64_t before = g_allocations.load();
    void *volatile p = std::malloc(64);
    std::free(p);
    CHECK(g_allocations.load() - before == 2);
}

TEST_CASE("zero allocations during hso_render of a real volume, for every accelerator") {
    Volume v;
    if (have_dataset("hydrogen_atom_128x128x128_uint8.raw.gz")) {
        v = load_dataset("hydrogen_atom_128x128x128_uint8.raw.gz");
    } else {
        MESSAGE("../shared/data is missing: rendering a procedural volume instead");
        v = make_volume(HSO_VOXEL_UINT8, 128, 128, 128, [](uint32_t x, uint32_t y, uint32_t z) {
            return int32_t((x ^ y ^ z) & 0x3f);
        });
    }
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(8, 80, 0.2f));
    std::vector<float> px(160 * 120 * 4);
    hso_image im{px.data(), 160, 120, 0, HSO_FORMAT_RGBA32F};
    for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
        for (hso_shading s : {HSO_SHADING_NONE, HSO_SHADING_PHONG}) {
            CAPTURE(a);
            hso_render_desc rd{};
            rd.camera = orbit(v, 40, 30, 1.4, false);
            rd.accelerator = a;
            rd.shading = s;
            hso_render_stats stats;
            const uint64_t before = g_allocations.load();
            const hso_status status = hso_render(e.get(), &rd, &im, &stats);
            const uint64_t after = g_allocations.load();
            REQUIRE(status == HSO_OK);
            CHECK(stats.samples > 0);
            CHECK(after - before == 0);
        }
    }
    // Transfer-function changes (tables and the distance-map rebuild) allocate nothing either.
    const Table t = ramp_table(20, 120, 0.5f);
    const hso_transfer_function_desc td = t.desc();
    const uint64_t before = g_allocations.load();
    REQUIRE(hso_engine_set_transfer_function(e.get(), &td) == HSO_OK);
    CHECK(g_allocations.load() - before == 0);
}

TEST_CASE("zero allocations during hso_render and a transfer-function change, float32 with NaN and inf") {
    const Volume v = make_float_volume(64, 60, 56, [](uint32_t x, uint32_t y, uint32_t z) -> float {
        const uint32_t h = hash3(x, y, z, 3);
        if (h % 97 == 0) return NAN;
        if (h % 89 == 0) return h & 1 ? INFINITY : -INFINITY;
        return float(std::sin(0.2 * x) * std::cos(0.15 * y) * 40.0 - 0.5 * double(z));
    });
    hso_engine_desc d = engine_desc(v, 2, true);
    d.preintegration = 1;
    Engine e(d);
    REQUIRE(e.status() == HSO_OK);
    set_table(e, ramp_table(-20, 40, 0.2f));
    std::vector<float> px(96 * 80 * 4);
    hso_image im{px.data(), 96, 80, 0, HSO_FORMAT_RGBA32F};
    for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
        for (uint32_t pre = 0; pre < 2; ++pre) {
            CAPTURE(a);
            CAPTURE(pre);
            hso_render_desc rd{};
            rd.camera = orbit(v, 40, 30, 1.4, false);
            rd.accelerator = a;
            rd.shading = HSO_SHADING_PHONG;
            rd.preintegrate = pre;
            hso_render_stats stats;
            const uint64_t before = g_allocations.load();
            const hso_status status = hso_render(e.get(), &rd, &im, &stats);
            const uint64_t after = g_allocations.load();
            REQUIRE(status == HSO_OK);
            CHECK(stats.samples > 0);
            CHECK(after - before == 0);
        }
    }
    const Table t = ramp_table(0, 30, 0.5f);
    const hso_transfer_function_desc td = t.desc();
    const uint64_t before = g_allocations.load();
    REQUIRE(hso_engine_set_transfer_function(e.get(), &td) == HSO_OK);
    CHECK(g_allocations.load() - before == 0);
}

TEST_CASE("zero allocations during a label-map render and a label-table change") {
    const Volume v = label_volume(HSO_VOXEL_UINT16, 48, 40, 36);
    Engine e(engine_desc(v, 2, true));
    REQUIRE(e.status() == HSO_OK);
    const Table labels = label_table(8);
    const hso_transfer_function_desc ld = labels.desc();
    uint64_t before = g_allocations.load();
    REQUIRE(hso_engine_set_transfer_function(e.get(), &ld) == HSO_OK);  // the distance map too
    CHECK(g_allocations.load() - before == 0);
    std::vector<float> px(64 * 48 * 4);
    hso_image im{px.data(), 64, 48, 0, HSO_FORMAT_RGBA32F};
    for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP})
        for (hso_shading s : {HSO_SHADING_NONE, HSO_SHADING_PHONG}) {
            CAPTURE(a);
            CAPTURE(s);
            hso_render_desc rd{};
            rd.camera = orbit(v, 40, 30, 1.4, false);
            rd.accelerator = a;
            rd.shading = s;
            hso_render_stats stats;
            before = g_allocations.load();
            const hso_status status = hso_render(e.get(), &rd, &im, &stats);
            const uint64_t after = g_allocations.load();
            REQUIRE(status == HSO_OK);
            CHECK(stats.samples > 0);
            CHECK(after - before == 0);
        }
}
