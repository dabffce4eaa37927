// The AVX2 kernel: 8 lattice points along a ray at a time. This file alone is compiled with
// -mavx2 (engine/CMakeLists.txt); it runs only where simd_level.cpp found AVX2.
#include "lanes_avx2.h"
#include "kernel_body.h"

namespace hso {
extern const Kernel kAvx2Kernel;
const Kernel kAvx2Kernel = make_kernel<avx2::Lanes>(HSO_SIMD_AVX2);
}  // namespace hso
