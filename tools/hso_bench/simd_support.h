// Which SIMD levels the engine can run on this machine, asked of the engine itself (not of
// cpuid): the report must say which levels ran, and the levels section runs each of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace hso_bench {

struct SimdSupport {
    hso_simd automatic;             // what HSO_SIMD_AUTO picks (hso_engine_info.simd)
    uint32_t automatic_lanes;       // and its hso_engine_info.simd_lanes
    std::vector<hso_simd> levels;   // every level an engine accepts, scalar first
};

// Creates a tiny one-worker engine per level (a level the CPU or build lacks is refused with
// HSO_ERROR_SIMD_UNSUPPORTED). Throws ToolError on any other failure.
SimdSupport simd_support();

// "avx512 (16 lanes); levels scalar, avx2, avx512": what AUTO picks and what an engine accepts,
// for the report's machine line.
std::string simd_support_text(const SimdSupport &s);
// "scalar, avx2, avx512".
std::string simd_level_list(const SimdSupport &s);

}  // namespace hso_bench
