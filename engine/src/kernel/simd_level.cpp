// resolve_simd(), kernel_for() and scalar_integrator(): see simd_level.h, kernel.h and
// setup/kernel_types.h.
#include "kernel/simd_level.h"

#include "hso_platform/cpu.h"
#include "kernel/kernel.h"

namespace hso {

// HSO_KERNEL_<LEVEL>: whether this build compiled kernel_<level>.cpp (HSO_SIMD_LEVELS,
// engine/CMakeLists.txt). A level it did not is refused as one the CPU lacks.
extern const Kernel kScalarKernel;
#if HSO_KERNEL_AVX2
extern const Kernel kAvx2Kernel;
#endif
#if HSO_KERNEL_AVX512
extern const Kernel kAvx512Kernel;
#endif

const Kernel *kernel_for(hso_simd level) {
    switch (level) {
        case HSO_SIMD_SCALAR: return &kScalarKernel;
#if HSO_KERNEL_AVX2
        case HSO_SIMD_AVX2: return &kAvx2Kernel;
#endif
#if HSO_KERNEL_AVX512
        case HSO_SIMD_AVX512: return &kAvx512Kernel;
#endif
        default: return nullptr;
    }
}

IntegrateRun scalar_integrator(IntegratorKind kind, VoxelKind type) {
    return kScalarKernel.integrate[uint32_t(kind)][uint32_t(type)];
}

ShadePoint scalar_shade_point(VoxelKind type) { return kScalarKernel.shade_point[uint32_t(type)]; }

namespace {

bool available(hso_simd level, const platform::CpuFeatures &cpu) {
    if (!kernel_for(level)) return false;
    switch (level) {
        case HSO_SIMD_SCALAR: return true;
        case HSO_SIMD_AVX2: return cpu.avx2;
        case HSO_SIMD_AVX512: return cpu.avx512;
        default: return false;
    }
}

}  // namespace

hso_status resolve_simd(uint32_t requested, hso_simd *out) {
    *out = HSO_SIMD_SCALAR;
    if (requested > HSO_SIMD_AVX512) return HSO_ERROR_INVALID_ENUM;
    const platform::CpuFeatures cpu = platform::cpu_features();
    if (requested == HSO_SIMD_AUTO) {
        if (available(HSO_SIMD_AVX512, cpu))
            *out = HSO_SIMD_AVX512;
        else if (available(HSO_SIMD_AVX2, cpu))
            *out = HSO_SIMD_AVX2;
        return HSO_OK;
    }
    if (!available(hso_simd(requested), cpu)) return HSO_ERROR_SIMD_UNSUPPORTED;
    *out = hso_simd(requested);
    return HSO_OK;
}

}  // namespace hso
