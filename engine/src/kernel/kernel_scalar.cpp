// The scalar kernel: one lattice point at a time. The reference every SIMD level must equal,
// and the only kernel on CPUs without AVX2. Compiled for baseline x86-64 like the rest.
#include "base/lanes_scalar.h"
#include "kernel/kernel_body.h"
#include "traverse/trace.h"
#include "traverse/traverse_distance_map.h"
#include "traverse/traverse_octree.h"

namespace hso {

extern const Kernel kScalarKernel;
const Kernel kScalarKernel = make_kernel<scalar::Lanes>(HSO_SIMD_SCALAR);

// The only copies of the scalar octree traversal: the default compiled as such, and one for
// every other octree, leap rule and mode (OctreeRuns' flags). Every scalar render and the
// SIMD traversals' too-long rays come here (render.cpp, traverse_octree_lanes.h).
void trace_octree_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                         WorkerCounters &counters, bool skewed, bool exact) {
    if (!skewed && exact && rs.projection == Projection::Composite) {
        OctreeRuns<false> source(rs, ray, acc);
        trace_ray(rs, ray, source, integrate, acc, counters);
        return;
    }
    OctreeRuns<true> source(rs, ray, acc, skewed, exact);
    trace_ray(rs, ray, source, integrate, acc, counters);
}

void trace_distance_map_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                               WorkerCounters &counters) {
    DistanceMapRuns source(rs, ray, acc);
    trace_ray(rs, ray, source, integrate, acc, counters);
}

}  // namespace hso
