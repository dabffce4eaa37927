// What the processor offers: the engine picks its SIMD level from this once, when an engine is
// created, and the benchmarks print it next to their timings.
#pragma once

#include <cstdint>

namespace hso::platform {

struct CpuFeatures {
    bool sse41;
    bool avx2;      // AVX2 instructions and the OS saves YMM state
    bool fma;
    bool avx512;    // AVX-512 F, BW, VL and DQ, and the OS saves ZMM and mask state
    uint32_t logical_cores;  // online logical processors, at least 1
};

// CPUID and XGETBV on x86-64 (all false elsewhere); cheap, allocation-free, thread safe.
CpuFeatures cpu_features();

}  // namespace hso::platform
