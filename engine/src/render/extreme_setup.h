// A projection's ExtremeSetup (projection.h) from the engine's voxels and transfer function.
#pragma once

#include "arena/engine.h"
#include "classify/projection.h"

namespace hso {

// The clamp range, grid and bin bounds of MIP (maximum) or MinIP (hso.h PROJECTIONS).
void fill_extreme(const Engine &e, bool maximum, ExtremeSetup *x);

}  // namespace hso
