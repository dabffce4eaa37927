// The scalar kernel: one lattice point at a time. The reference every SIMD level must equal,
// and the only kernel on CPUs without AVX2. Compiled for baseline x86-64 like the rest.
#include "kernel/kernel_body.h"

namespace hso {
namespace scalar {
struct Lanes {
    static constexpr int W = 1;
};
}  // namespace scalar

extern const Kernel kScalarKernel;
const Kernel kScalarKernel = make_kernel<scalar::Lanes>(HSO_SIMD_SCALAR);

}  // namespace hso
