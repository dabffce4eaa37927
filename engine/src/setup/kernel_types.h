// The contract between the set-up and the kernels: the types of the functions a kernel table
// holds (kernel/kernel.h) and that the traversals and integrators are written against, so that
// traverse/ and integrate/ never include the table itself.
#pragma once

#include <cstdint>

#include "base/counters.h"
#include "base/ray.h"
#include "base/run.h"
#include "hso/hso.h"
#include "setup/render_setup.h"

namespace hso {

// integrate_run() (integrate.h) of one level and voxel type: samples and composites the points
// of `run` in order (shaded if rs.shade); true when the ray terminated, with *stop = the
// terminating point.
using IntegrateRun = bool (*)(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                              WorkerCounters &counters, int64_t *stop);

struct RayBatch;

// integrate_batch() (integrate_batch.h) of one level, voxel type and shading, or
// integrate_batch_segments() (integrate_batch_segments.h) of one level and voxel type: the runs
// of up to W rays at once, one per lane (plain classification and pre-integration at the SIMD
// levels; nullptr elsewhere).
using IntegrateBatch = void (*)(const RenderSetup &rs, RayBatch &batch);

// The integrators of a kernel table (kernel/kernel.h), by row: the modes of the integrator
// skeleton (integrate/integrate_skeleton.h), each read once per run whatever it tests at run
// time (shading, MIP or MinIP).
enum class IntegratorKind : uint32_t {
    Points,     // plain classification (integrate.h)
    Segments,   // pre-integrated (integrate_segments.h)
    Extreme,    // MIP and MinIP (integrate_extreme.h)
    Labels,     // label tables (integrate_labels.h)
    Count
};

// The scalar kernel's integrator of `kind` for voxel type `type`. The SIMD integrators hand it
// the runs too long for their lanes (the same bits), so no scalar copy of an integrator is
// compiled with their instruction set (kernel_isolation). Defined with the tables
// (kernel/simd_level.cpp).
IntegrateRun scalar_integrator(IntegratorKind kind, VoxelKind type);

// The scalar kernel's shading of one point (integrate.h, shade_point) for voxel type `type`:
// what the SIMD levels call for a batch with a single visible lane.
using ShadePoint = void (*)(const RenderSetup &rs, const float view[3], const float p[3], float rgb[3]);
ShadePoint scalar_shade_point(VoxelKind type);

// The scalar octree traversal (traverse_octree.h, either octree and leap rule, projections
// included) of one ray: every ray of a scalar render and of a traversal without lanes, and the
// rays too long for the SIMD traversals' 32-bit lanes; one copy for every level, compiled with
// the scalar kernel (kernel/kernel_scalar.cpp).
void trace_octree_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                         WorkerCounters &counters, bool skewed, bool exact);

// make_ray() for pixels (x0 + i, y), i = 0 .. n - 1, into out[i] (n <= kTileSize); the SIMD
// levels compute several at once (ray_lanes.h), bit for bit as make_ray does.
using RowRays = void (*)(const PreparedRender &pr, uint32_t x0, uint32_t n, uint32_t y, Ray *out);

// A tile of pixels through a traversal that runs many rays at once, one per lane
// (traverse_octree_lanes.h); `pixels` is the image's first row and `rays` the worker's room for
// the tile's rays (kTileRays, in the caller's block: Engine::tile_rays). With `batch` (not
// nullptr) the lanes' runs are sampled across rays by it, else one ray at a time by `integrate`.
using LaneTile = void (*)(const PreparedRender &pr, PixelRect rect, unsigned char *pixels, Ray *rays,
                          IntegrateRun integrate, IntegrateBatch batch, WorkerCounters &counters);

}  // namespace hso
