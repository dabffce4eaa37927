// The sampling kernels: one table per SIMD level. kernel_scalar.cpp, kernel_avx2.cpp and
// kernel_avx512.cpp each compile kernel_body.h for their instruction set (per-file compiler
// flags; the rest of the library stays baseline x86-64), and the engine picks one table when it
// is created (simd_level.cpp). The traversals do not depend on the level: they are compiled once
// (trace.h, render.cpp) and hand each run to the table's integrator. A kernel reads only a
// RenderSetup: no kernel sees the engine object or the job system.
#pragma once

#include <cstdint>

#include "counters.h"
#include "hso/hso.h"
#include "ray.h"
#include "render_setup.h"
#include "run.h"

namespace hso {

// Voxel types in table order.
enum class VoxelKind : uint32_t { Uint8, Uint16, Int16, Float32, Count };

// The table row of voxel type T (for kernels that borrow another level's copy of a function).
template <class T>
constexpr VoxelKind voxel_kind_of() {
    return __is_same(T, float) ? VoxelKind::Float32
           : sizeof(T) == 1    ? VoxelKind::Uint8
           : T(-1) < T(0)      ? VoxelKind::Int16
                               : VoxelKind::Uint16;
}

// integrate_run() (integrate.h) of one level, voxel type and shading: samples and composites the
// points of `run` in order; true when the ray terminated, with *stop = the terminating point.
using IntegrateRun = bool (*)(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                              WorkerCounters &counters, int64_t *stop);

struct RayBatch;

// integrate_batch() (integrate_batch.h) of one level, voxel type and shading: the runs of up to
// W rays at once, one per lane (plain classification at the SIMD levels; nullptr elsewhere).
using IntegrateBatch = void (*)(const RenderSetup &rs, RayBatch &batch);

constexpr uint32_t kTileSize = 16;   // pixels per side of the square tiles the workers take

// Pixels [x0, x1) x [y0, y1) of the image.
// make_ray() for pixels (x0 + i, y), i = 0 .. n - 1, into out[i] (n <= kTileSize); the SIMD
// levels compute several at once (ray_lanes.h), bit for bit as make_ray does.
using RowRays = void (*)(const PreparedRender &pr, uint32_t x0, uint32_t n, uint32_t y, Ray *out);

// A tile of pixels through a traversal that runs many rays at once, one per lane
// (traverse_octree_lanes.h); `pixels` is the image's first row. With `batch` (not nullptr) the
// lanes' runs are sampled across rays by it, else one ray at a time by `integrate`.
using LaneTile = void (*)(const PreparedRender &pr, PixelRect rect, unsigned char *pixels, IntegrateRun integrate,
                          IntegrateBatch batch, WorkerCounters &counters);

struct Kernel {
    hso_simd level;
    uint32_t lanes;
    IntegrateRun integrate[uint32_t(VoxelKind::Count)][2];  // [type][shade]
    IntegrateRun integrate_segments[uint32_t(VoxelKind::Count)][2];  // pre-integrated, [type][shade]
    IntegrateRun integrate_extreme[uint32_t(VoxelKind::Count)][2];   // projections, [type][MinIP]
    IntegrateRun integrate_labels[uint32_t(VoxelKind::Count)][2];    // label tables, [type][shade]
    IntegrateBatch integrate_batch[uint32_t(VoxelKind::Count)][2];   // across rays, [type][shade]
    LaneTile octree[2][2];   // [half-skewed][exact leaps]; nullptr: the scalar traversal
    LaneTile distance_map;   // nullptr: the scalar traversal
    RowRays rays;
};

// The kernel of a level, or nullptr if this build has none (the SIMD levels exist on x86-64).
const Kernel *kernel_for(hso_simd level);

}  // namespace hso
