// Value ranges of float32 voxels for the octree nodes and the distance map's cells: which of the
// 256 bins (Quantizer) every sample blended from a set of voxels can fall in, NaN and inf
// included. The sample is IEEE float arithmetic (volume.h); Classifier::position() clamps a NaN
// scalar to table position 0 (like -inf) and +inf to the last entry. So:
//   finite voxels      their bins (1 .. 254), which bin_node_ranges widens by the blend's rounding;
//   NaN or -inf voxel  bin 0 (the blend may be NaN or -inf, both classified at the low end);
//   +inf voxel         bins 0 and 255 (+inf, or NaN where its weight is 0 or -inf meets it);
//   |value| or spread >= 2^126: bins 0 and 255, since b - a or a rounded sum may overflow to
//   +-inf and then give NaN. Below that no blend of three nested lerps leaves the float range.
// Bin 0 stands for the first table row and bin 255 for the last (bin_node_ranges), so a node's
// bins then cover every sample, and skipping the node stays exact.
#pragma once

#include <cfloat>
#include <cstdint>

#include "base/compiler.h"
#include "octree/octree.h"

namespace hso {

constexpr float kFloatOverflowGuard = 0x1p126f;

struct FloatRange {
    float lo = FLT_MAX, hi = -FLT_MAX;   // finite voxels only; lo > hi while there is none
    bool finite = false;
    bool low_end = false, high_end = false;

    HSO_INLINE void add(float v) {
        if (v >= -FLT_MAX && v <= FLT_MAX) {  // false for NaN and +-inf
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
            finite = true;
        } else if (v > 0.0f) {                 // +inf
            low_end = high_end = true;
        } else {                               // NaN or -inf
            low_end = true;
        }
    }
};

inline RangeNode float_node(const Quantizer &q, const FloatRange &r) {
    uint8_t lo = 0, hi = 0;
    if (r.finite) {
        lo = q.bin_float(r.lo);
        hi = q.bin_float(r.hi);
        if (r.hi >= kFloatOverflowGuard || r.lo <= -kFloatOverflowGuard ||
            double(r.hi) - double(r.lo) >= double(kFloatOverflowGuard)) {
            lo = 0;
            hi = 255;
        }
    }
    if (r.low_end) lo = 0;
    if (r.high_end) hi = 255;
    return RangeNode{lo, hi};
}

}  // namespace hso
