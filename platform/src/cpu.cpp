// hso_platform/cpu.h: CPUID and XGETBV on x86-64, sysconf for the core count.
//
// An instruction set counts only if the CPU has it *and* the OS saves its registers on a context
// switch (XCR0): a hypervisor may hide AVX-512 state even where CPUID reports the instructions.
#include "hso_platform/cpu.h"

#include <unistd.h>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace hso::platform {
namespace {

#if defined(__x86_64__)
uint64_t xgetbv0() {
    uint32_t lo, hi;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return uint64_t(hi) << 32 | lo;
}
#endif

}  // namespace

CpuFeatures cpu_features() {
    CpuFeatures f{};
#if defined(__x86_64__)
    uint32_t a, b, c, d;
    if (__get_cpuid(1, &a, &b, &c, &d)) {
        f.sse41 = (c >> 19) & 1;
        const bool osxsave = (c >> 27) & 1, avx = (c >> 28) & 1;
        f.fma = (c >> 12) & 1;
        const uint64_t xcr0 = osxsave ? xgetbv0() : 0;
        const bool ymm_state = (xcr0 & 0x6) == 0x6;           // SSE and AVX state
        const bool zmm_state = (xcr0 & 0xe6) == 0xe6;         // + opmask, ZMM_Hi256, Hi16_ZMM
        if (__get_cpuid_count(7, 0, &a, &b, &c, &d)) {
            f.avx2 = avx && ymm_state && ((b >> 5) & 1);
            const bool avx512f = (b >> 16) & 1, avx512dq = (b >> 17) & 1, avx512bw = (b >> 30) & 1,
                       avx512vl = (b >> 31) & 1;
            f.avx512 = f.avx2 && zmm_state && avx512f && avx512dq && avx512bw && avx512vl;
        }
        f.fma = f.fma && ymm_state;
    }
#endif
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    f.logical_cores = n > 0 ? uint32_t(n) : 1u;
    return f;
}

}  // namespace hso::platform
