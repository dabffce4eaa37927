// What one render runs, decided in one place from its resolved options before anything is set
// up: the traversal that walks its rays and the kernel's functions for that traversal and for
// its integrator. What a choice needs to know about the data is worked out when the data
// changes (the octree at hso_engine_create, the projections' choice at each transfer function),
// so a render only looks it up.
#pragma once

#include <cstdint>

#include "arena/engine.h"
#include "kernel/kernel.h"
#include "setup/render_setup.h"

namespace hso {

enum class Traversal : uint32_t { None, Octree, HalfSkewed, DistanceMap };

struct RenderPlan {
    Traversal traversal;
    bool exact;                 // the octrees' leaps: exact (else the distance templates)
    LaneTile lanes;             // the kernel's traversal across rays, or nullptr: the scalar one
    IntegrateRun integrate;     // the kernel's integrator of one ray's runs
    IntegrateBatch across;      // its integrator across rays, or nullptr
};

RenderPlan plan_render(const Engine &e, const RenderOptions &o);

// At each transfer-function change: whether the octree pays for MIP and for MinIP under it
// (render_plan.cpp), kept in e->tf.octree_pays.
void decide_projection_traversals(Engine *e);

}  // namespace hso
