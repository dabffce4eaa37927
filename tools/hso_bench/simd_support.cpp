#include "simd_support.h"

#include <cstdlib>
#include <initializer_list>

#include "common/core/engine_session.h"
#include "common/core/tool_error.h"

namespace hso_bench {
namespace {

// A 2x2x2 engine at `level`: its info, or false if the level is refused.
bool probe(hso_simd level, hso_engine_info *info) {
    static const uint8_t voxels[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    hso_engine_desc desc{};
    desc.volume.voxels = voxels;
    desc.volume.type = HSO_VOXEL_UINT8;
    desc.volume.dims[0] = desc.volume.dims[1] = desc.volume.dims[2] = 2;
    desc.worker_count = 1;   // no thread to start
    desc.simd = level;
    hso_memory_requirements req{};
    const hso_status q = hso_engine_memory_requirements(&desc, &req);
    if (q == HSO_ERROR_SIMD_UNSUPPORTED) return false;
    hso_tools::check(q, std::string("memory query at SIMD level ") + hso_tools::simd_name(level));
    const size_t size = (req.size + req.alignment - 1) & ~(req.alignment - 1);
    void *block = std::aligned_alloc(req.alignment, size);
    if (!block) throw hso_tools::ToolError("cannot allocate a probe engine");
    hso_engine *engine = nullptr;
    hso_status s = hso_engine_create(&desc, block, req.size, &engine);
    if (s == HSO_OK) s = hso_engine_get_info(engine, info);
    hso_engine_destroy(engine);
    std::free(block);
    if (s == HSO_ERROR_SIMD_UNSUPPORTED) return false;
    hso_tools::check(s, std::string("probe engine at SIMD level ") + hso_tools::simd_name(level));
    return true;
}

}  // namespace

SimdSupport simd_support() {
    SimdSupport out{};
    hso_engine_info info{};
    probe(HSO_SIMD_AUTO, &info);   // AUTO is never refused
    out.automatic = info.simd;
    out.automatic_lanes = info.simd_lanes;
    for (hso_simd level : {HSO_SIMD_SCALAR, HSO_SIMD_AVX2, HSO_SIMD_AVX512})
        if (probe(level, &info)) out.levels.push_back(level);
    return out;
}

std::string simd_level_list(const SimdSupport &s) {
    std::string levels;
    for (hso_simd l : s.levels) levels += (levels.empty() ? "" : ", ") + std::string(hso_tools::simd_name(l));
    return levels;
}

std::string simd_support_text(const SimdSupport &s) {
    const std::string levels = simd_level_list(s);
    return std::string(hso_tools::simd_name(s.automatic)) + " (" + std::to_string(s.automatic_lanes) +
           " lanes); levels " + levels;
}

}  // namespace hso_bench
