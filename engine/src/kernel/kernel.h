// The sampling kernels: one table per SIMD level. kernel_scalar.cpp, kernel_avx2.cpp and
// kernel_avx512.cpp each compile kernel_body.h for their instruction set (per-file compiler
// flags; the rest of the library stays baseline x86-64), and the engine picks one table when it
// is created (simd_level.cpp). The traversals do not depend on the level: they are compiled once
// (trace.h, render.cpp) and hand each run to the table's integrator. A kernel reads only a
// RenderSetup: no kernel sees the engine object or the job system.
#pragma once

#include "setup/kernel_types.h"

namespace hso {

struct Kernel {
    hso_simd level;
    uint32_t lanes;
    // Along one ray, [kind][type]: each reads RenderSetup::shade (once per run, or per visible
    // sample where that measured neutral) and the projection, so no entry is compiled twice for
    // either.
    IntegrateRun integrate[uint32_t(IntegratorKind::Count)][uint32_t(VoxelKind::Count)];
    // Across rays, [type][shade]: the shaded batch is another loop (lanes wait to be shaded).
    IntegrateBatch integrate_batch[uint32_t(VoxelKind::Count)][2];
    // Pre-integration across rays, [type]: one loop reading RenderSetup::shade.
    IntegrateBatch integrate_batch_segments[uint32_t(VoxelKind::Count)];
    LaneTile octree;         // either octree, either leap (PreparedRender::options); nullptr: the scalar traversal
    LaneTile distance_map;   // nullptr: the scalar traversal
    RowRays rays;
    ShadePoint shade_point[uint32_t(VoxelKind::Count)];  // the scalar kernel's only
};

// The kernel of a level, or nullptr if this build has none (the SIMD levels exist on x86-64, and
// only those HSO_SIMD_LEVELS lists).
const Kernel *kernel_for(hso_simd level);

}  // namespace hso
