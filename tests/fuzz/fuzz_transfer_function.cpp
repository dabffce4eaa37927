// libFuzzer target: the transfer-function text parser (tools/common/core/transfer_function_file.cpp)
// and what the tools do with its result.
//
// Input: the text of a transfer-function file. parse_transfer_function() may refuse it with
// hso_tools::ToolError; anything else is a finding. What it accepts must hold what it promises
// (at least one point; scalars finite and non-decreasing; colour and opacity in [0, 1]), the
// table baked from it must hold values in [0, 1] whenever its window is a finite float range,
// and the engine must take that table (HSO_OK) or refuse it as a transfer function; an
// accepted table renders the same image with every accelerator as without.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "hso/hso.h"

namespace {

[[noreturn]] void finding(const std::string &what) {
    std::fprintf(stderr, "fuzz_transfer_function: %s\n", what.c_str());
    std::abort();
}

// A small engine (one worker: no threads) shared by every input.
struct Rig {
    uint8_t voxels[5 * 4 * 3];
    void *block = nullptr;
    hso_engine *engine = nullptr;
    Rig() {
        for (size_t i = 0; i < sizeof voxels; ++i) voxels[i] = uint8_t(i * 37 % 256);
        hso_engine_desc d{};
        d.volume.voxels = voxels;
        d.volume.dims[0] = 5;
        d.volume.dims[1] = 4;
        d.volume.dims[2] = 3;
        d.worker_count = 1;
        d.build_distance_map = 1;
        hso_memory_requirements req;
        if (hso_engine_memory_requirements(&d, &req) != HSO_OK) finding("rig: memory query");
        block = std::aligned_alloc(req.alignment, (req.size + req.alignment - 1) & ~(req.alignment - 1));
        if (hso_engine_create(&d, block, req.size, &engine) != HSO_OK) finding("rig: create");
    }
};

Rig &rig() {
    static Rig r;
    return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const std::string text(reinterpret_cast<const char *>(data), size);
    std::vector<hso_tools::ControlPoint> points;
    try {
        points = hso_tools::parse_transfer_function(text, "fuzz");
    } catch (const hso_tools::ToolError &) {
        return 0;
    }
    if (points.empty()) finding("accepted a text without points");
    for (size_t i = 0; i < points.size(); ++i) {
        if (!std::isfinite(points[i].scalar)) finding("accepted a non-finite scalar");
        if (i > 0 && points[i].scalar < points[i - 1].scalar) finding("accepted decreasing scalars");
        for (float c : points[i].rgba)
            if (!(c >= 0.0f && c <= 1.0f)) finding("accepted a colour or opacity outside [0, 1]");
    }
    const uint32_t entries = 2 + uint32_t(size % 255);
    const hso_tools::TransferTable t = hso_tools::bake_transfer_function(points, entries);
    if (t.rgba.size() != size_t(entries) * 4) finding("baked table of the wrong size");
    const bool finite_window = std::isfinite(t.lo) && std::isfinite(t.hi) && std::fabs(t.lo) < 1e30f &&
                               std::fabs(t.hi) < 1e30f;
    if (finite_window)
        for (float v : t.rgba)
            if (!(v >= 0.0f && v <= 1.0f)) finding("baked a value outside [0, 1] over a finite window");
    const hso_transfer_function_desc d = t.desc();
    const hso_status s = hso_engine_set_transfer_function(rig().engine, &d);
    if (s != HSO_OK && s != HSO_ERROR_INVALID_TRANSFER_FUNCTION)
        finding(std::string("set_transfer_function returned ") + hso_status_string(s));
    if (s != HSO_OK) return 0;
    float ref[6 * 5 * 4], img[6 * 5 * 4];
    hso_render_desc rd{};
    rd.accelerator = HSO_ACCEL_NONE;
    hso_image im{ref, 6, 5, 0, HSO_FORMAT_RGBA32F};
    if (hso_render(rig().engine, &rd, &im, nullptr) != HSO_OK) finding("render failed");
    for (float p : ref)
        if (!std::isfinite(p)) finding("non-finite pixel");
    for (hso_accelerator a : {HSO_ACCEL_OCTREE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
        rd.accelerator = a;
        im.pixels = img;
        if (hso_render(rig().engine, &rd, &im, nullptr) != HSO_OK) finding("render failed");
        if (std::memcmp(ref, img, sizeof ref) != 0) finding("an accelerator differs from HSO_ACCEL_NONE");
    }
    return 0;
}
