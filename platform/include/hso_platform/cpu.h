// What the processor offers, for reports (benchmarks print it next to their timings).
#pragma once

#include <cstdint>

namespace hso::platform {

struct CpuFeatures {
    bool sse41;
    bool avx2;
    bool fma;
    uint32_t logical_cores;  // online logical processors, at least 1
};

CpuFeatures cpu_features();

}  // namespace hso::platform
