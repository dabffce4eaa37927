// hso_platform/cpu.h: CPUID on x86 (through the compiler's builtins), sysconf for the core count.
#include "hso_platform/cpu.h"

#include <unistd.h>

namespace hso::platform {

CpuFeatures cpu_features() {
    CpuFeatures f{};
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    f.sse41 = __builtin_cpu_supports("sse4.1");
    f.avx2 = __builtin_cpu_supports("avx2");
    f.fma = __builtin_cpu_supports("fma");
#endif
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    f.logical_cores = n > 0 ? uint32_t(n) : 1u;
    return f;
}

}  // namespace hso::platform
