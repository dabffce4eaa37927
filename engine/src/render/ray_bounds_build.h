// Building the ray bounds of one render (setup/ray_bounds.h says what they are): the visible
// octants of a coarse level projected into the per-block depth tables in the engine's block.
#pragma once

#include "setup/ray_bounds.h"

namespace hso {

struct Engine;
struct PreparedRender;
struct RenderPlan;

// The bounds of one render (composite, plain classification, an octree accelerator); others get
// active = false. The tables live in the engine's block; the workers project the octants.
void build_ray_bounds(Engine *e, const PreparedRender &pr, const RenderPlan &plan, RayBounds *out);

}  // namespace hso
