// Every API function against every class of invalid argument, table-driven: each case names the
// exact status it must return, and failures must leave outputs cleared and images untouched.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>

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

}  // namespace

TEST_CASE("hso_engine_memory_requirements and hso_engine_create reject bad engine descs") {
    const Volume v = small_volume();
    static const uint16_t wide[64 * 8 * 8] = {};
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
        {"overflowing slice size",
         [](hso_engine_desc &d) { d.volume.row_stride = SIZE_MAX / 4, d.volume.dims[1] = 16; }, HSO_ERROR_SIZE_OVERFLOW},
        {"too many workers", [](hso_engine_desc &d) { d.worker_count = HSO_MAX_WORKERS + 1; }, HSO_ERROR_INVALID_ARGUMENT},
        {"too many levels", [](hso_engine_desc &d) { d.octree_levels = HSO_MAX_OCTREE_LEVELS + 1; },
         HSO_ERROR_INVALID_ARGUMENT},
        {"distance map flag 2", [](hso_engine_desc &d) { d.build_distance_map = 2; }, HSO_ERROR_INVALID_ARGUMENT},
    };
    for (const DescCase &c : cases) {
        CAPTURE(c.what);
        hso_engine_desc d = engine_desc(v);
        c.spoil(d);
        hso_memory_requirements req;
        std::memset(&req, 0x5A, sizeof req);
        CHECK(hso_engine_memory_requirements(&d, &req) == c.expected);
        CHECK(req.size == 0);  // cleared on failure
        alignas(64) static unsigned char block[1 << 16];
        hso_engine *e = reinterpret_cast<hso_engine *>(block);
        CHECK(hso_engine_create(&d, block, sizeof block, &e) == c.expected);
        CHECK(e == nullptr);
    }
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
    for (int s = HSO_OK; s >= HSO_ERROR_THREAD; --s) {
        const std::string text = hso_status_string(hso_status(s));
        CHECK(text != "unknown status");
        seen.insert(text);
    }
    CHECK(seen.size() == size_t(1 - HSO_ERROR_THREAD));
    CHECK(std::string(hso_status_string(hso_status(-1000))) == "unknown status");
    CHECK(std::string(hso_status_string(hso_status(5))) == "unknown status");
}
