// Every API function against every class of invalid argument, table-driven: each case names the
// exact status it must return, and failures must leave outputs cleared and images untouched.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <thread>

#include "support/test_support.h"

using namespace hso_test;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

Volume small_volume() {
    return make_volume(HSO_VOXEL_UINT8, 8, 8, 8, [](uint32_t x, uint32_t y, uint32_t z) { return int32_t(x * y * z); });
}

// Stores any 32-bit value in an enum field, as a C caller can (a C++ cast would be undefined).
template <class E>
void set_bits(E &field, int32_t value) {
    std::memcpy(&field, &value, sizeof field);
}

struct DescCase {
    const char *what;
    std::function<void(hso_engine_desc &)> spoil;
    hso_status expected;
};

// The desc spoiled by `c` is refused by both calls with c.expected: the requirements are
// cleared, no engine is returned and the caller's block is not written.
void check_refused(const Volume &v, const DescCase &c) {
    CAPTURE(c.what);
    hso_engine_desc d = engine_desc(v);
    c.spoil(d);
    hso_memory_requirements req;
    std::memset(&req, 0x5A, sizeof req);
    CHECK(hso_engine_memory_requirements(&d, &req) == c.expected);
    CHECK(req.size == 0);
    CHECK(req.alignment == 0);
    alignas(64) static unsigned char block[1 << 16];
    std::memset(block, 0x3C, sizeof block);
    hso_engine *e = reinterpret_cast<hso_engine *>(block);
    CHECK(hso_engine_create(&d, block, sizeof block, &e) == c.expected);
    CHECK(e == nullptr);
    bool untouched = true;
    for (unsigned char b : block) untouched = untouched && b == 0x3C;
    CHECK(untouched);
}

}  // namespace

TEST_CASE("hso_engine_memory_requirements and hso_engine_create reject bad engine descs") {
    const Volume v = small_volume();
    alignas(8) static const uint16_t wide[64 * 8 * 8] = {};  // 8-aligned: float32 needs 4
    const std::vector<DescCase> cases = {
        {"null voxels", [](hso_engine_desc &d) { d.volume.voxels = nullptr; }, HSO_ERROR_NULL_POINTER},
        {"zero dim", [](hso_engine_desc &d) { d.volume.dims[1] = 0; }, HSO_ERROR_INVALID_DIMS},
        {"dim above max", [](hso_engine_desc &d) { d.volume.dims[2] = HSO_MAX_DIM + 1; }, HSO_ERROR_INVALID_DIMS},
        {"unknown voxel type", [](hso_engine_desc &d) { set_bits(d.volume.type, 7); }, HSO_ERROR_INVALID_ENUM},
        {"negative spacing", [](hso_engine_desc &d) { d.volume.spacing[0] = -1; }, HSO_ERROR_INVALID_SPACING},
        {"NaN spacing", [](hso_engine_desc &d) { d.volume.spacing[1] = kNaN; }, HSO_ERROR_INVALID_SPACING},
        {"infinite spacing", [](hso_engine_desc &d) { d.volume.spacing[2] = kInf; }, HSO_ERROR_INVALID_SPACING},
        {"spacings 2000x apart", [](hso_engine_desc &d) { d.volume.spacing[0] = 0.001f, d.volume.spacing[1] = 2; },
         HSO_ERROR_INVALID_SPACING},
        {"row stride below a row", [](hso_engine_desc &d) { d.volume.row_stride = 7; }, HSO_ERROR_INVALID_STRIDE},
        {"slice stride below a slice", [](hso_engine_desc &d) { d.volume.slice_stride = 63; }, HSO_ERROR_INVALID_STRIDE},
        {"odd row stride for uint16",
         [](hso_engine_desc &d) { d.volume.type = HSO_VOXEL_UINT16, d.volume.voxels = wide, d.volume.row_stride = 17; },
         HSO_ERROR_INVALID_STRIDE},
        {"misaligned uint16 voxels",
         [](hso_engine_desc &d) {
             d.volume.type = HSO_VOXEL_INT16;
             d.volume.voxels = reinterpret_cast<const unsigned char *>(wide) + 1;
         },
         HSO_ERROR_INVALID_STRIDE},
        {"float32 row stride not a multiple of 4",
         [](hso_engine_desc &d) { d.volume.type = HSO_VOXEL_FLOAT32, d.volume.voxels = wide, d.volume.row_stride = 34; },
         HSO_ERROR_INVALID_STRIDE},
        {"float32 row stride below a row (8 voxels, 28 bytes)",
         [](hso_engine_desc &d) { d.volume.type = HSO_VOXEL_FLOAT32, d.volume.voxels = wide, d.volume.row_stride = 28; },
         HSO_ERROR_INVALID_STRIDE},
        {"float32 slice stride not a multiple of 4",
         [](hso_engine_desc &d) { d.volume.type = HSO_VOXEL_FLOAT32, d.volume.voxels = wide, d.volume.slice_stride = 258; },
         HSO_ERROR_INVALID_STRIDE},
        {"float32 voxels 2 bytes off 4-byte alignment",
         [](hso_engine_desc &d) {
             d.volume.type = HSO_VOXEL_FLOAT32;
             d.volume.voxels = wide + 1;
         },
         HSO_ERROR_INVALID_STRIDE},
        {"overflowing slice size",
         [](hso_engine_desc &d) { d.volume.row_stride = SIZE_MAX / 4, d.volume.dims[1] = 16; }, HSO_ERROR_SIZE_OVERFLOW},
        {"too many workers", [](hso_engine_desc &d) { d.worker_count = HSO_MAX_WORKERS + 1; }, HSO_ERROR_INVALID_ARGUMENT},
        {"too many levels", [](hso_engine_desc &d) { d.octree_levels = HSO_MAX_OCTREE_LEVELS + 1; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"distance map flag 2", [](hso_engine_desc &d) { d.build_distance_map = 2; }, HSO_ERROR_INVALID_ARGUMENT},
        {"simd level 4", [](hso_engine_desc &d) { set_bits(d.simd, 4); }, HSO_ERROR_INVALID_ENUM},
        {"simd level FORCE_32", [](hso_engine_desc &d) { set_bits(d.simd, 0x7fffffff); }, HSO_ERROR_INVALID_ENUM},
        {"simd level -1", [](hso_engine_desc &d) { set_bits(d.simd, -1); }, HSO_ERROR_INVALID_ENUM},
    };
    for (const DescCase &c : cases) check_refused(v, c);
    hso_memory_requirements req;
    CHECK(hso_engine_memory_requirements(nullptr, &req) == HSO_ERROR_NULL_POINTER);
    const hso_engine_desc good = engine_desc(v);
    CHECK(hso_engine_memory_requirements(&good, nullptr) == HSO_ERROR_NULL_POINTER);
    hso_engine *e = nullptr;
    CHECK(hso_engine_create(&good, nullptr, 1 << 20, &e) == HSO_ERROR_NULL_POINTER);
    CHECK(hso_engine_create(nullptr, nullptr, 0, &e) == HSO_ERROR_NULL_POINTER);
    alignas(64) static unsigned char block[64];
    CHECK(hso_engine_create(&good, block, sizeof block, nullptr) == HSO_ERROR_NULL_POINTER);
    CHECK(hso_engine_create(&good, block, sizeof block, &e) == HSO_ERROR_OUT_OF_MEMORY);
}

TEST_CASE("SIMD levels: each available one is the engine's level, AUTO the widest, a missing one is refused") {
    const Volume v = small_volume();
    const hso_simd widest = simd_level_available(HSO_SIMD_AVX512) ? HSO_SIMD_AVX512
                            : simd_level_available(HSO_SIMD_AVX2) ? HSO_SIMD_AVX2
                                                                  : HSO_SIMD_SCALAR;
    CHECK(simd_level_available(HSO_SIMD_SCALAR));  // the reference runs on every CPU
    for (hso_simd level : {HSO_SIMD_AUTO, HSO_SIMD_SCALAR, HSO_SIMD_AVX2, HSO_SIMD_AVX512}) {
        const std::string name = simd_level_name(level);
        CAPTURE(name);
        hso_engine_desc d = engine_desc(v);
        d.simd = level;
        if (!simd_level_available(level)) {
            // Refused by the memory query and by create alike, nothing written.
            check_refused(v, {"a level this CPU lacks", [level](hso_engine_desc &x) { x.simd = level; },
                              HSO_ERROR_SIMD_UNSUPPORTED});
            continue;
        }
        Engine e(d);
        REQUIRE(e.status() == HSO_OK);
        hso_engine_info info;
        REQUIRE(hso_engine_get_info(e.get(), &info) == HSO_OK);
        const hso_simd expected = level == HSO_SIMD_AUTO ? widest : level;
        CHECK(info.simd == expected);
        CHECK(info.simd != HSO_SIMD_AUTO);
        const uint32_t lanes = expected == HSO_SIMD_AVX512 ? 16u : (expected == HSO_SIMD_AVX2 ? 8u : 1u);
        CHECK(info.simd_lanes == lanes);
    }
}

TEST_CASE("the largest volume the API accepts can be queried (and is too large to overflow)") {
    static const uint16_t one = 0;
    hso_engine_desc d{};
    d.volume.voxels = &one;
    d.volume.dims[0] = d.volume.dims[1] = d.volume.dims[2] = HSO_MAX_DIM;
    d.volume.type = HSO_VOXEL_UINT16;
    d.build_distance_map = 1;
    hso_memory_requirements req;
    REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
    const double cells = double(HSO_MAX_DIM) * HSO_MAX_DIM * HSO_MAX_DIM;
    CHECK(double(req.distance_map_bytes) >= 3.0 * cells);
    CHECK(double(req.size) > 3.0 * cells);
}

TEST_CASE("hso_engine_set_transfer_function rejects bad tables and keeps the old one") {
    const Volume v = small_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    const Table good = ramp_table(0, 255, 0.5f);
    struct TfCase {
        const char *what;
        std::function<void(hso_transfer_function_desc &, std::vector<float> &)> spoil;
        hso_status expected;
    };
    const std::vector<TfCase> cases = {
        {"null table", [](hso_transfer_function_desc &d, std::vector<float> &) { d.rgba = nullptr; }, HSO_ERROR_NULL_POINTER},
        {"zero entries", [](hso_transfer_function_desc &d, std::vector<float> &) { d.entry_count = 0; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"too many entries", [](hso_transfer_function_desc &d, std::vector<float> &) { d.entry_count = 4097; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"NaN window", [](hso_transfer_function_desc &d, std::vector<float> &) { d.window_lo = kNaN; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"infinite window", [](hso_transfer_function_desc &d, std::vector<float> &) { d.window_hi = kInf; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"empty window", [](hso_transfer_function_desc &d, std::vector<float> &) { d.window_hi = d.window_lo; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"reversed window", [](hso_transfer_function_desc &d, std::vector<float> &) { d.window_hi = -5; },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"window too narrow for float", [](hso_transfer_function_desc &d, std::vector<float> &) {
             d.window_lo = 0, d.window_hi = 1e-38f; }, HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"NaN entry", [](hso_transfer_function_desc &d, std::vector<float> &t) { t[9] = kNaN, d.rgba = t.data(); },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"opacity above 1", [](hso_transfer_function_desc &d, std::vector<float> &t) { t[7] = 1.5f, d.rgba = t.data(); },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
        {"negative colour", [](hso_transfer_function_desc &d, std::vector<float> &t) { t[4] = -0.1f, d.rgba = t.data(); },
         HSO_ERROR_INVALID_TRANSFER_FUNCTION},
    };
    set_table(e, good);
    hso_render_desc rd{};
    rd.camera = orbit(v, 10, 10, 1.5, false);
    const std::vector<float> before = render_f32(e, rd, 16, 16);
    for (const TfCase &c : cases) {
        CAPTURE(c.what);
        std::vector<float> table = good.rgba;
        hso_transfer_function_desc d = good.desc();
        c.spoil(d, table);
        CHECK(hso_engine_set_transfer_function(e.get(), &d) == c.expected);
        CHECK(same_bits(render_f32(e, rd, 16, 16), before));  // the previous table is in force
    }
    CHECK(hso_engine_set_transfer_function(e.get(), nullptr) == HSO_ERROR_NULL_POINTER);
    const hso_transfer_function_desc gd = good.desc();
    CHECK(hso_engine_set_transfer_function(nullptr, &gd) == HSO_ERROR_NULL_POINTER);
}

TEST_CASE("hso_render rejects bad render descs, cameras and images without touching the image") {
    const Volume v = small_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    std::vector<float> px(8 * 8 * 4, 7.0f);
    hso_image im{px.data(), 8, 8, 0, HSO_FORMAT_RGBA32F};
    hso_render_desc rd{};
    hso_render_stats stats;
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_ERROR_NO_TRANSFER_FUNCTION);
    set_table(e, ramp_table(0, 255, 0.5f));
    CHECK(hso_render(e.get(), &rd, &im, &stats) == HSO_OK);

    struct RenderCase {
        const char *what;
        std::function<void(hso_render_desc &, hso_image &)> spoil;
        hso_status expected;
    };
    const std::vector<RenderCase> cases = {
        {"null pixels", [](hso_render_desc &, hso_image &i) { i.pixels = nullptr; }, HSO_ERROR_NULL_POINTER},
        {"zero width", [](hso_render_desc &, hso_image &i) { i.width = 0; }, HSO_ERROR_INVALID_IMAGE},
        {"height above max", [](hso_render_desc &, hso_image &i) { i.height = HSO_MAX_IMAGE_DIM + 1; }, HSO_ERROR_INVALID_IMAGE},
        {"stride below a row", [](hso_render_desc &, hso_image &i) { i.row_stride = 8 * 16 - 4; }, HSO_ERROR_INVALID_STRIDE},
        {"stride not a multiple of 4", [](hso_render_desc &, hso_image &i) { i.row_stride = 8 * 16 + 2; }, HSO_ERROR_INVALID_STRIDE},
        {"unknown format", [](hso_render_desc &, hso_image &i) { set_bits(i.format, 9); }, HSO_ERROR_INVALID_ENUM},
        {"misaligned float pixels", [](hso_render_desc &, hso_image &i) {
             i.pixels = static_cast<unsigned char *>(i.pixels) + 2; }, HSO_ERROR_INVALID_IMAGE},
        {"overflowing image", [](hso_render_desc &, hso_image &i) { i.row_stride = (SIZE_MAX / 2) & ~size_t(3); }, HSO_ERROR_SIZE_OVERFLOW},
        {"step too small", [](hso_render_desc &r, hso_image &) { r.step = 1e-4f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"step too large", [](hso_render_desc &r, hso_image &) { r.step = 100; }, HSO_ERROR_INVALID_ARGUMENT},
        {"NaN step", [](hso_render_desc &r, hso_image &) { r.step = kNaN; }, HSO_ERROR_INVALID_ARGUMENT},
        {"negative step", [](hso_render_desc &r, hso_image &) { r.step = -0.5f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"termination above 1", [](hso_render_desc &r, hso_image &) { r.termination_opacity = 1.5f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"NaN termination", [](hso_render_desc &r, hso_image &) { r.termination_opacity = kNaN; }, HSO_ERROR_INVALID_ARGUMENT},
        {"NaN background", [](hso_render_desc &r, hso_image &) { r.background[2] = kNaN; }, HSO_ERROR_INVALID_ARGUMENT},
        {"background above 1", [](hso_render_desc &r, hso_image &) { r.background[0] = 2; }, HSO_ERROR_INVALID_ARGUMENT},
        {"unknown shading", [](hso_render_desc &r, hso_image &) { set_bits(r.shading, 5); }, HSO_ERROR_INVALID_ENUM},
        {"unknown accelerator", [](hso_render_desc &r, hso_image &) { set_bits(r.accelerator, 9); }, HSO_ERROR_INVALID_ENUM},
        {"negative enum", [](hso_render_desc &r, hso_image &) { set_bits(r.accelerator, -1); }, HSO_ERROR_INVALID_ENUM},
        {"unknown leap", [](hso_render_desc &r, hso_image &) { set_bits(r.leap, 7); }, HSO_ERROR_INVALID_ENUM},
        {"unknown resume", [](hso_render_desc &r, hso_image &) { set_bits(r.resume, 9); }, HSO_ERROR_INVALID_ENUM},
        {"jitter flag 2", [](hso_render_desc &r, hso_image &) { r.jitter = 2; }, HSO_ERROR_INVALID_ARGUMENT},
        {"distance map not built", [](hso_render_desc &r, hso_image &) { r.accelerator = HSO_ACCEL_DISTANCE_MAP; },
         HSO_ERROR_NOT_BUILT},
        {"unknown projection", [](hso_render_desc &r, hso_image &) { set_bits(r.camera.projection, 3); }, HSO_ERROR_INVALID_ENUM},
        {"NaN position", [](hso_render_desc &r, hso_image &) { r.camera.position[0] = kNaN; }, HSO_ERROR_INVALID_ARGUMENT},
        {"infinite target", [](hso_render_desc &r, hso_image &) { r.camera.target[1] = -kInf; }, HSO_ERROR_INVALID_ARGUMENT},
        {"NaN up", [](hso_render_desc &r, hso_image &) { r.camera.up[2] = kNaN; }, HSO_ERROR_INVALID_ARGUMENT},
        {"position equals target", [](hso_render_desc &r, hso_image &) {
             r.camera.position[0] = r.camera.target[0] = 3, r.camera.position[1] = r.camera.target[1] = 4; }, HSO_ERROR_INVALID_CAMERA},
        {"up parallel to view", [](hso_render_desc &r, hso_image &) {
             r.camera.position[2] = -10, r.camera.up[2] = 1; }, HSO_ERROR_INVALID_CAMERA},
        {"field of view 180", [](hso_render_desc &r, hso_image &) { r.camera.position[2] = -10, r.camera.fov_y_degrees = 180; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"negative field of view", [](hso_render_desc &r, hso_image &) { r.camera.position[2] = -10, r.camera.fov_y_degrees = -1; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"negative view height", [](hso_render_desc &r, hso_image &) {
             r.camera.position[2] = -10, r.camera.projection = HSO_PROJECTION_ORTHOGRAPHIC, r.camera.view_height = -2; },
         HSO_ERROR_INVALID_ARGUMENT},
    };
    for (const RenderCase &c : cases) {
        CAPTURE(c.what);
        std::vector<float> pixels(8 * 8 * 4 + 4, 7.0f);
        hso_image image{pixels.data(), 8, 8, 0, HSO_FORMAT_RGBA32F};
        hso_render_desc desc{};
        c.spoil(desc, image);
        std::memset(&stats, 0x5A, sizeof stats);
        CHECK(hso_render(e.get(), &desc, &image, &stats) == c.expected);
        CHECK(stats.rays == 0);
        bool untouched = true;
        for (float p : pixels) untouched = untouched && p == 7.0f;
        CHECK(untouched);
    }
    CHECK(hso_render(nullptr, &rd, &im, nullptr) == HSO_ERROR_NULL_POINTER);
    CHECK(hso_render(e.get(), nullptr, &im, nullptr) == HSO_ERROR_NULL_POINTER);
    CHECK(hso_render(e.get(), &rd, nullptr, nullptr) == HSO_ERROR_NULL_POINTER);
}

TEST_CASE("calls on a destroyed engine are refused, destroy(NULL) is a no-op") {
    const Volume v = small_volume();
    const hso_engine_desc d = engine_desc(v);
    hso_memory_requirements req;
    REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
    std::vector<unsigned char> raw(req.size + 64);
    unsigned char *block = raw.data() + (64 - reinterpret_cast<uintptr_t>(raw.data()) % 64) % 64;
    hso_engine *e = nullptr;
    REQUIRE(hso_engine_create(&d, block, req.size, &e) == HSO_OK);
    hso_engine_destroy(e);
    hso_engine_destroy(e);        // twice: still harmless
    hso_engine_destroy(nullptr);
    const Table t = ramp_table(0, 255, 0.5f);
    const hso_transfer_function_desc td = t.desc();
    CHECK(hso_engine_set_transfer_function(e, &td) == HSO_ERROR_INVALID_ARGUMENT);
    hso_render_desc rd{};
    std::vector<float> px(16);
    hso_image im{px.data(), 2, 2, 0, HSO_FORMAT_RGBA32F};
    CHECK(hso_render(e, &rd, &im, nullptr) == HSO_ERROR_INVALID_ARGUMENT);
    hso_engine_info info;
    CHECK(hso_engine_get_info(e, &info) == HSO_ERROR_INVALID_ARGUMENT);
    CHECK(hso_engine_get_info(nullptr, &info) == HSO_ERROR_NULL_POINTER);
    CHECK(hso_engine_get_info(e, nullptr) == HSO_ERROR_NULL_POINTER);
}

TEST_CASE("every status has its own string") {
    std::set<std::string> seen;
    for (int s = HSO_OK; s >= HSO_ERROR_INVALID_BRICK; --s) {
        const std::string text = hso_status_string(hso_status(s));
        CHECK(text != "unknown status");
        seen.insert(text);
    }
    CHECK(seen.size() == size_t(1 - HSO_ERROR_INVALID_BRICK));
    CHECK(std::string(hso_status_string(HSO_ERROR_SIMD_UNSUPPORTED)).find("SIMD") != std::string::npos);
    CHECK(std::string(hso_status_string(hso_status(-1000))) == "unknown status");
    CHECK(std::string(hso_status_string(hso_status(5))) == "unknown status");
}

// ------------------------------------------------------------------------------------------
// More classes (issue 5): values at the edges of every field's range, handles that are not
// engines, calls in the wrong order, and the same engine from two threads.
// ------------------------------------------------------------------------------------------

TEST_CASE("more bad engine descs: extreme values in every field") {
    const Volume v = small_volume();
    static const uint16_t wide[64 * 8 * 8] = {};
    const std::vector<DescCase> cases = {
        {"dim UINT32_MAX", [](hso_engine_desc &d) { d.volume.dims[0] = UINT32_MAX; }, HSO_ERROR_INVALID_DIMS},
        {"all dims zero", [](hso_engine_desc &d) { d.volume.dims[0] = d.volume.dims[1] = d.volume.dims[2] = 0; },
         HSO_ERROR_INVALID_DIMS},
        {"voxel type -1", [](hso_engine_desc &d) { set_bits(d.volume.type, -1); }, HSO_ERROR_INVALID_ENUM},
        {"voxel type FORCE_32", [](hso_engine_desc &d) { set_bits(d.volume.type, 0x7fffffff); }, HSO_ERROR_INVALID_ENUM},
        {"spacing -0.0 is the default, but -1e-40 is negative",
         [](hso_engine_desc &d) { d.volume.spacing[0] = -0.0f, d.volume.spacing[1] = -1e-40f; }, HSO_ERROR_INVALID_SPACING},
        {"spacing -infinity", [](hso_engine_desc &d) { d.volume.spacing[2] = -kInf; }, HSO_ERROR_INVALID_SPACING},
        {"spacing FLT_MAX next to 1", [](hso_engine_desc &d) { d.volume.spacing[0] = 3.4e38f; }, HSO_ERROR_INVALID_SPACING},
        {"row stride SIZE_MAX", [](hso_engine_desc &d) { d.volume.row_stride = SIZE_MAX; }, HSO_ERROR_SIZE_OVERFLOW},
        {"slice stride SIZE_MAX", [](hso_engine_desc &d) { d.volume.slice_stride = SIZE_MAX; }, HSO_ERROR_SIZE_OVERFLOW},
        {"odd slice stride for int16",
         [](hso_engine_desc &d) { d.volume.type = HSO_VOXEL_INT16, d.volume.voxels = wide, d.volume.slice_stride = 129; },
         HSO_ERROR_INVALID_STRIDE},
        {"slice stride one byte short of its rows",
         [](hso_engine_desc &d) { d.volume.row_stride = 16, d.volume.slice_stride = 16 * 7 + 7; }, HSO_ERROR_INVALID_STRIDE},
        {"worker count UINT32_MAX", [](hso_engine_desc &d) { d.worker_count = UINT32_MAX; }, HSO_ERROR_INVALID_ARGUMENT},
        {"octree levels UINT32_MAX", [](hso_engine_desc &d) { d.octree_levels = UINT32_MAX; }, HSO_ERROR_INVALID_ARGUMENT},
        {"distance map flag UINT32_MAX", [](hso_engine_desc &d) { d.build_distance_map = UINT32_MAX; },
         HSO_ERROR_INVALID_ARGUMENT},
    };
    for (const DescCase &c : cases) check_refused(v, c);
    // The edges that are valid: denormal and huge (but within 1000x) spacings, 8 workers, 16 levels.
    for (const float s : {1e-40f, 1e30f}) {
        CAPTURE(s);
        hso_engine_desc d = engine_desc(v, HSO_MAX_WORKERS, true, HSO_MAX_OCTREE_LEVELS);
        d.volume.spacing[0] = d.volume.spacing[1] = d.volume.spacing[2] = s;
        Engine e(d);
        REQUIRE(e.status() == HSO_OK);
        set_table(e, ramp_table(0, 255, 0.5f));
        std::vector<float> px(8 * 8 * 4, -1.0f);
        hso_image im{px.data(), 8, 8, 0, HSO_FORMAT_RGBA32F};
        hso_render_desc rd{};  // the default camera frames the volume at any scale
        CHECK(hso_render(e.get(), &rd, &im, nullptr) == HSO_OK);
        bool finite = true;
        for (float p : px) finite = finite && std::isfinite(p) && p >= 0.0f && p <= 1.0f;
        CHECK(finite);
    }
}

TEST_CASE("more bad transfer functions and render descs: extreme values") {
    const Volume v = small_volume();
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    const Table good = ramp_table(0, 255, 0.5f);
    std::vector<float> table = good.rgba;
    hso_transfer_function_desc d = good.desc();
    d.entry_count = UINT32_MAX;  // 4 * count overflows 32 bits: must be refused before any read
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
    d = good.desc();
    d.window_lo = -kInf;
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
    d = good.desc();
    table[2] = 1.0000001f;  // colour just above 1
    d.rgba = table.data();
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
    table = good.rgba;
    table[11] = -kInf;
    d.rgba = table.data();
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
    // Valid edges: -0.0 opacities, a window spanning the whole float range, one entry.
    table = good.rgba;
    for (size_t i = 3; i < table.size(); i += 4) table[i] = -0.0f;
    d = good.desc();
    d.rgba = table.data();
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_OK);
    d = good.desc();
    d.window_lo = -3.4e38f;
    d.window_hi = 3.4e38f;
    CHECK(hso_engine_set_transfer_function(e.get(), &d) == HSO_OK);
    set_table(e, good);

    struct RenderCase {
        const char *what;
        std::function<void(hso_render_desc &, hso_image &)> spoil;
        hso_status expected;
    };
    const std::vector<RenderCase> cases = {
        {"infinite step", [](hso_render_desc &r, hso_image &) { r.step = kInf; }, HSO_ERROR_INVALID_ARGUMENT},
        {"step just below 1/1024", [](hso_render_desc &r, hso_image &) { r.step = 0.00097656f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"step just above 64", [](hso_render_desc &r, hso_image &) { r.step = 64.00001f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"denormal step", [](hso_render_desc &r, hso_image &) { r.step = 1e-40f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"negative termination", [](hso_render_desc &r, hso_image &) { r.termination_opacity = -0.5f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"infinite termination", [](hso_render_desc &r, hso_image &) { r.termination_opacity = kInf; }, HSO_ERROR_INVALID_ARGUMENT},
        {"negative background", [](hso_render_desc &r, hso_image &) { r.background[3] = -0.25f; }, HSO_ERROR_INVALID_ARGUMENT},
        {"infinite background", [](hso_render_desc &r, hso_image &) { r.background[1] = kInf; }, HSO_ERROR_INVALID_ARGUMENT},
        {"infinite field of view", [](hso_render_desc &r, hso_image &) { r.camera.position[2] = -10, r.camera.fov_y_degrees = kInf; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"NaN field of view", [](hso_render_desc &r, hso_image &) { r.camera.position[2] = -10, r.camera.fov_y_degrees = kNaN; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"field of view 179.0001", [](hso_render_desc &r, hso_image &) { r.camera.position[2] = -10, r.camera.fov_y_degrees = 179.0001f; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"NaN view height", [](hso_render_desc &r, hso_image &) {
             r.camera.position[2] = -10, r.camera.projection = HSO_PROJECTION_ORTHOGRAPHIC, r.camera.view_height = kNaN; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"infinite view height", [](hso_render_desc &r, hso_image &) {
             r.camera.position[2] = -10, r.camera.projection = HSO_PROJECTION_ORTHOGRAPHIC, r.camera.view_height = kInf; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"orthographic position equals target", [](hso_render_desc &r, hso_image &) {
             r.camera.projection = HSO_PROJECTION_ORTHOGRAPHIC, r.camera.position[0] = r.camera.target[0] = 1; },
         HSO_ERROR_INVALID_CAMERA},
        {"position and target one float ulp apart at 1e6", [](hso_render_desc &r, hso_image &) {
             r.camera.position[0] = 1e6f, r.camera.target[0] = std::nextafter(1e6f, 2e6f); }, HSO_ERROR_INVALID_CAMERA},
        {"up antiparallel to the view", [](hso_render_desc &r, hso_image &) {
             r.camera.position[2] = -10, r.camera.up[2] = -3; }, HSO_ERROR_INVALID_CAMERA},
        {"projection -1", [](hso_render_desc &r, hso_image &) { set_bits(r.camera.projection, -1); }, HSO_ERROR_INVALID_ENUM},
        {"shading FORCE_32", [](hso_render_desc &r, hso_image &) { set_bits(r.shading, 0x7fffffff); }, HSO_ERROR_INVALID_ENUM},
        {"resume -2", [](hso_render_desc &r, hso_image &) { set_bits(r.resume, -2); }, HSO_ERROR_INVALID_ENUM},
        {"leap 3", [](hso_render_desc &r, hso_image &) { set_bits(r.leap, 3); }, HSO_ERROR_INVALID_ENUM},
        {"width UINT32_MAX", [](hso_render_desc &, hso_image &i) { i.width = UINT32_MAX; }, HSO_ERROR_INVALID_IMAGE},
        {"width above max", [](hso_render_desc &, hso_image &i) { i.width = HSO_MAX_IMAGE_DIM + 1; }, HSO_ERROR_INVALID_IMAGE},
        {"zero height", [](hso_render_desc &, hso_image &i) { i.height = 0; }, HSO_ERROR_INVALID_IMAGE},
        {"row stride SIZE_MAX", [](hso_render_desc &, hso_image &i) { i.row_stride = SIZE_MAX & ~size_t(3); },
         HSO_ERROR_SIZE_OVERFLOW},
        {"format -1", [](hso_render_desc &, hso_image &i) { set_bits(i.format, -1); }, HSO_ERROR_INVALID_ENUM},
    };
    for (const RenderCase &c : cases) {
        CAPTURE(c.what);
        std::vector<float> pixels(8 * 8 * 4 + 4, 7.0f);
        hso_image image{pixels.data(), 8, 8, 0, HSO_FORMAT_RGBA32F};
        hso_render_desc desc{};
        c.spoil(desc, image);
        hso_render_stats stats;
        std::memset(&stats, 0x5A, sizeof stats);
        CHECK(hso_render(e.get(), &desc, &image, &stats) == c.expected);
        CHECK(stats.rays == 0);
        CHECK(stats.samples == 0);
        bool untouched = true;
        for (float p : pixels) untouched = untouched && p == 7.0f;
        CHECK(untouched);
    }
}

TEST_CASE("handles that are not engines, and calls in the wrong order") {
    const Volume v = small_volume();
    const Table t = ramp_table(0, 255, 0.5f);
    const hso_transfer_function_desc td = t.desc();
    hso_render_desc rd{};
    std::vector<float> px(4 * 4 * 4, 7.0f);
    hso_image im{px.data(), 4, 4, 0, HSO_FORMAT_RGBA32F};
    // A zeroed block and a block of noise, passed as engines: refused, nothing written.
    alignas(64) static unsigned char fake[8192];
    for (int pattern = 0; pattern < 2; ++pattern) {
        CAPTURE(pattern);
        for (size_t i = 0; i < sizeof fake; ++i) fake[i] = pattern ? (unsigned char)(i * 131 + 7) : 0;
        unsigned char copy[sizeof fake];
        std::memcpy(copy, fake, sizeof fake);
        hso_engine *e = reinterpret_cast<hso_engine *>(fake);
        CHECK(hso_engine_set_transfer_function(e, &td) == HSO_ERROR_INVALID_ARGUMENT);
        hso_render_stats stats;
        CHECK(hso_render(e, &rd, &im, &stats) == HSO_ERROR_INVALID_ARGUMENT);
        CHECK(stats.rays == 0);
        hso_engine_info info;
        CHECK(hso_engine_get_info(e, &info) == HSO_ERROR_INVALID_ARGUMENT);
        CHECK(info.memory_size == 0);
        hso_engine_destroy(e);  // not an engine: a no-op
        CHECK(std::memcmp(copy, fake, sizeof fake) == 0);
    }
    bool untouched = true;
    for (float p : px) untouched = untouched && p == 7.0f;
    CHECK(untouched);

    // Wrong order on a real engine: render before any transfer function, a failed first
    // transfer function (still none in force), then the right order; after destroy, the same
    // block makes a new engine that renders the same image.
    const hso_engine_desc d = engine_desc(v, 2, true);
    hso_memory_requirements req;
    REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
    std::vector<unsigned char> raw(req.size + 64);
    unsigned char *block = raw.data() + (64 - reinterpret_cast<uintptr_t>(raw.data()) % 64) % 64;
    std::vector<float> first, second;
    for (int round = 0; round < 2; ++round) {
        CAPTURE(round);
        hso_engine *e = nullptr;
        REQUIRE(hso_engine_create(&d, block, req.size, &e) == HSO_OK);
        rd.accelerator = HSO_ACCEL_DISTANCE_MAP;
        CHECK(hso_render(e, &rd, &im, nullptr) == HSO_ERROR_NO_TRANSFER_FUNCTION);
        hso_transfer_function_desc bad = td;
        bad.window_hi = bad.window_lo;
        CHECK(hso_engine_set_transfer_function(e, &bad) == HSO_ERROR_INVALID_TRANSFER_FUNCTION);
        CHECK(hso_render(e, &rd, &im, nullptr) == HSO_ERROR_NO_TRANSFER_FUNCTION);
        untouched = true;
        for (float p : px) untouched = untouched && p == 7.0f;
        CHECK(untouched);
        REQUIRE(hso_engine_set_transfer_function(e, &td) == HSO_OK);
        REQUIRE(hso_render(e, &rd, &im, nullptr) == HSO_OK);
        (round == 0 ? first : second) = px;
        std::fill(px.begin(), px.end(), 7.0f);
        hso_engine_destroy(e);
        CHECK(hso_render(e, &rd, &im, nullptr) == HSO_ERROR_INVALID_ARGUMENT);
    }
    CHECK(same_bits(first, second));
}

TEST_CASE("the same engine from two threads: an overlapping call gets HSO_ERROR_BUSY and changes nothing") {
    const Volume v = make_volume(HSO_VOXEL_UINT8, 96, 96, 96, [](uint32_t x, uint32_t y, uint32_t z) {
        return int32_t(((x * 7) ^ (y * 13) ^ (z * 3)) & 255);
    });
    Engine e(engine_desc(v, 1, true));
    REQUIRE(e.status() == HSO_OK);
    const Table a = ramp_table(0, 255, 0.05f), b = band_table(0, 255, 100, 200, 0.5f);
    set_table(e, a);
    hso_render_desc small_rd{};
    small_rd.camera = orbit(v, 20, 30, 1.5, false);
    const std::vector<float> with_a = render_f32(e, small_rd, 8, 8);
    set_table(e, b);
    const std::vector<float> with_b = render_f32(e, small_rd, 8, 8);
    set_table(e, a);
    REQUIRE(!same_bits(with_a, with_b));

    SUBCASE("set_transfer_function while a render runs") {
        hso_render_desc slow_rd{};
        slow_rd.accelerator = HSO_ACCEL_NONE;
        slow_rd.step = 0.1f;
        slow_rd.termination_opacity = 1.0f;
        std::vector<float> px(48 * 48 * 4);
        hso_image im{px.data(), 48, 48, 0, HSO_FORMAT_RGBA32F};
        std::atomic<bool> started{false}, done{false};
        hso_status slow_status = HSO_OK;
        std::thread slow([&] {
            started = true;
            do slow_status = hso_render(e.get(), &slow_rd, &im, nullptr);
            while (slow_status == HSO_ERROR_BUSY);
            done = true;
        });
        while (!started) std::this_thread::yield();
        // Alternate b and a until one call is refused. Nothing here may throw while `slow`
        // is joinable, and the render may start between any two calls: track which table
        // the last accepted call put in force rather than assuming it.
        bool saw_busy = false, b_in_force = false;
        const hso_transfer_function_desc ad = a.desc(), bd = b.desc();
        hso_status other = HSO_OK;
        while (!done && !saw_busy) {
            const hso_status s = hso_engine_set_transfer_function(e.get(), b_in_force ? &ad : &bd);
            if (s == HSO_OK) b_in_force = !b_in_force;
            else if (s == HSO_ERROR_BUSY) saw_busy = true;
            else other = s;
        }
        slow.join();
        CHECK(other == HSO_OK);
        CHECK(slow_status == HSO_OK);
        CHECK(saw_busy);
        // The refused call changed nothing: the last table accepted is still in force.
        CHECK(same_bits(render_f32(e, small_rd, 8, 8), b_in_force ? with_b : with_a));
    }
    SUBCASE("render and get_info while set_transfer_function rebuilds the distance map") {
        std::atomic<bool> started{false}, done{false};
        hso_status tf_status = HSO_OK;
        std::thread slow([&] {
            started = true;
            const hso_transfer_function_desc bd = b.desc();
            for (int i = 0; i < 20 && !done; ++i) {  // each rebuilds the 96^3 distance map
                do tf_status = hso_engine_set_transfer_function(e.get(), &bd);
                while (tf_status == HSO_ERROR_BUSY);
            }
            done = true;
        });
        while (!started) std::this_thread::yield();
        bool saw_busy = false;
        std::vector<float> px(4 * 4 * 4, 7.0f);
        hso_image im{px.data(), 4, 4, 0, HSO_FORMAT_RGBA32F};
        while (!done && !saw_busy) {
            hso_render_stats stats;
            std::memset(&stats, 0x5A, sizeof stats);
            const hso_status s = hso_render(e.get(), &small_rd, &im, &stats);
            if (s == HSO_ERROR_BUSY) {
                saw_busy = true;
                CHECK(stats.rays == 0);  // cleared
                bool untouched = true;
                for (float p : px) untouched = untouched && p == 7.0f;
                CHECK(untouched);
            } else {
                CHECK(s == HSO_OK);
                std::fill(px.begin(), px.end(), 7.0f);
            }
        }
        done = true;
        slow.join();
        CHECK(tf_status == HSO_OK);
        CHECK(saw_busy);
        CHECK(same_bits(render_f32(e, small_rd, 8, 8), with_b));
    }
}
