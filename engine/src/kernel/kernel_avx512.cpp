// The AVX-512 kernel: 16 lattice points along a ray at a time. This file alone is compiled with
// -mavx512f -mavx512bw -mavx512vl -mavx512dq (engine/CMakeLists.txt); it runs only where
// simd_level.cpp found those and the OS saves their state.
#include "kernel/kernel_body.h"
#include "kernel/lanes_avx512.h"

namespace hso {
extern const Kernel kAvx512Kernel;
const Kernel kAvx512Kernel = make_kernel<avx512::Lanes>(HSO_SIMD_AVX512);
}  // namespace hso
