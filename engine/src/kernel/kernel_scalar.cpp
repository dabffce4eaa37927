// The scalar kernel: one lattice point at a time. The reference every SIMD level must equal,
// and the only kernel on CPUs without AVX2. Compiled for baseline x86-64 like the rest.
#include "base/lanes_scalar.h"
#include "kernel/kernel_body.h"
#include "traverse/trace.h"
#include "traverse/traverse_octree.h"

namespace hso {

extern const Kernel kScalarKernel;
const Kernel kScalarKernel = make_kernel<scalar::Lanes>(HSO_SIMD_SCALAR);

namespace {
template <bool Skewed, bool Exact>
void trace_octree(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                  WorkerCounters &counters) {
    OctreeRuns<Skewed, Exact, true> source(rs, ray, acc);  // projections too: one copy for any mode
    trace_ray(rs, ray, source, integrate, acc, counters);
}
}  // namespace

void trace_octree_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                         WorkerCounters &counters, bool skewed, bool exact) {
    if (skewed)
        return exact ? trace_octree<true, true>(rs, ray, acc, integrate, counters)
                     : trace_octree<true, false>(rs, ray, acc, integrate, counters);
    return exact ? trace_octree<false, true>(rs, ray, acc, integrate, counters)
                 : trace_octree<false, false>(rs, ray, acc, integrate, counters);
}

}  // namespace hso
