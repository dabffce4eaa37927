// Maximum and minimum intensity projections (hso.h, PROJECTIONS): what a ray keeps of its
// samples (its extreme so far), the bin bound the octrees skip against, and the pixel.
//
// A ray's extreme only ever grows (MIP) or shrinks (MinIP), so an octant whose values cannot
// beat it contributes nothing from then on: the octree traversals skip a node whose highest bin
// is at most RayAccum::bound (MIP) or whose lowest bin is at least it (MinIP). A skip decided on
// an older bound stays safe because the bound only moves the one way.
//
// Ties must skip too (a background at the window's low end is the common case), yet a float
// trilinear blend of voxels at most v can come out a few ulps above v. So each sample, after the
// clamp, is rounded down (MIP; up for MinIP) to a grid of g voxel units, g a power of two above
// twice the worst rounding a sample carries at the voxels' magnitude: a sample of an octant
// whose voxels are at most v then lands at most on v's grid point, and the octant can be
// skipped as soon as the extreme reaches that point. The image equals HSO_ACCEL_NONE's bit for
// bit, and the grid (1/2048 of a value for 8-bit data, 1/8 for 16-bit) is far below what a
// transfer function resolves.
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "base/ray.h"
#include "classify/classify.h"

namespace hso {

enum class Projection : uint32_t { Composite, Maximum, Minimum };

struct ExtremeSetup {
    float lo, hi;        // samples are clamped to [lo, hi] and then put on the grid
    float grid, inv_grid;  // g and 1 / g, powers of two
    float start;         // a ray's extreme before its first sample: lo (MIP) or hi (MinIP)
    float end;           // the extreme that ends a ray: hi (MIP) or lo (MinIP)
    // The integrator's view (integrate_extreme.h: a MinIP is the MIP of the negated samples):
    // sign 1 (MIP) or -1 (MinIP), and the clamp range and `end` times it.
    float sign, signed_lo, signed_hi, signed_end;
    // below[q]: the largest sample an octant whose highest bin is q can give (MIP);
    // above[q]: the smallest sample an octant whose lowest bin is q can give (MinIP).
    float below[256], above[256];
    const float *entries;   // the transfer function as given: r, g, b, alpha per entry
    int32_t last;           // entries - 1
};

// After the extreme changed: the bound that follows from it (MIP, the last bin q with
// below[q] <= extreme; MinIP, the first bin q with above[q] >= extreme), and the pixel it gives
// (the transfer function interpolated as given, premultiplied by its opacity). Out of line
// (projection.cpp): it runs once per run that changed the extreme, so one copy serves every
// kernel.
void settle_extreme(const ExtremeSetup &x, const Classifier &cl, bool maximum, RayAccum &acc);

// A ray that crosses the volume, before its first sample.
HSO_INLINE void start_extreme(const ExtremeSetup &x, const Classifier &cl, bool maximum, RayAccum &acc) {
    acc.extreme = x.start;
    settle_extreme(x, cl, maximum, acc);
}

}  // namespace hso
