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
// SIMD traversals' too-long rays come here (render.cpp, traverse_octree_lanes.h). The ray is
// copied into this frame: a reference to it could alias the counters (int64 and uint64), which
// would reload the ray's fields after every count.
template <class Source, class... Choices>
HSO_INLINE void trace_copy(const RenderSetup &rs, const Ray &given, RayAccum &acc, IntegrateRun integrate,
                           WorkerCounters &counters, Choices... choices) {
    const Ray ray = given;
    Source source(rs, ray, acc, choices...);
    trace_ray(rs, ray, source, integrate, acc, counters);
}

void trace_octree_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                         WorkerCounters &counters, bool skewed, bool exact) {
    if (!skewed && exact && rs.projection == Projection::Composite)
        return trace_copy<OctreeRuns<false>>(rs, ray, acc, integrate, counters);
    trace_copy<OctreeRuns<true>>(rs, ray, acc, integrate, counters, skewed, exact);
}

void trace_distance_map_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                               WorkerCounters &counters) {
    trace_copy<DistanceMapRuns>(rs, ray, acc, integrate, counters);
}

}  // namespace hso
