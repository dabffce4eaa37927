// The AVX2 kernel: 8 lattice points along a ray at a time. This file alone is compiled with
// -mavx2 (engine/CMakeLists.txt); it runs only where simd_level.cpp found AVX2.
#include "kernel/kernel_body.h"
#include "kernel/lanes_avx2.h"

namespace hso {
extern const Kernel kAvx2Kernel;
const Kernel kAvx2Kernel = make_kernel<avx2::Lanes>(HSO_SIMD_AVX2);
}  // namespace hso
