// Index math shared by the builders, the traversals and the tests: which cell a position lies
// in, which octant of the conventional octree C or the half-skewed overlay H holds a cell, and
// the boxes of those octants. Keep every such formula here and nowhere else.
//
// Cells: cell c (per axis, 0 <= c < dim) is the unit interval [c, c + 1) between voxel centres c
// and c + 1. The last cell, dim - 1, is the half-voxel margin up to the volume face (its "upper"
// voxel is clamped to dim - 1); positions in the lower margin [-0.5, 0) belong to cell 0.
// A trilinear sample in cell c reads voxels c and min(c + 1, dim - 1) on that axis.
//
// Level l >= 1 octants are w = 2^l cells wide.
//   C^l(i) covers cells [i w, (i + 1) w)               i = 0 .. ceil(dim / w) - 1
//   H^l(i) covers cells [i w + w/2, (i + 1) w + w/2)   i = 0 .. ceil((dim - w/2) / w) - 1, l >= 2
// (the paper's eq. 1 and 2). Cells below w/2 on an axis have no H octant at that level. An
// octant's value range covers the voxels its cells' samples read: [first cell, last cell + 1].
#pragma once

#include <cstdint>

#include "base/compiler.h"

namespace hso {

// A leaf's byte for HSO_RESUME_HIGHEST (build/leaf_levels.h): kTransparent | the level of the
// largest transparent octant holding it; or, for a leaf that is not transparent, the level of
// the largest octant holding it none of whose leaves is transparent (1: the leaf alone), whose
// lattice points the traversal adds to a run in one step. Either way `byte & (kTransparent - 1)`
// is the level the traversal moves to.
constexpr uint32_t kTransparent = 0x80;

// The cell of a coordinate, clamped into the grid; the one definition both the sampler and
// the traversals use, so they can never disagree about where a sample lies. Truncation equals
// floor for p >= 0 and every p < 0 clamps to cell 0 either way, so this is clamp(floor(p))
// without floor's cost (baseline x86-64 has no rounding instruction). Needs |p| < 2^31.
HSO_INLINE int32_t cell_of(float p, int32_t dim) {
    int32_t c = int32_t(p);
    c = c < 0 ? 0 : c;
    return c > dim - 1 ? dim - 1 : c;
}

HSO_INLINE uint32_t octant_width(uint32_t level) { return 1u << level; }

// Octants of C per axis at a level.
HSO_INLINE uint32_t conventional_count(uint32_t dim, uint32_t level) {
    const uint32_t w = octant_width(level);
    return (dim + w - 1) / w;
}

// Octants of H per axis at a level (0 for levels below 2 or axes too short to hold one).
HSO_INLINE uint32_t skewed_count(uint32_t dim, uint32_t level) {
    if (level < 2) return 0;
    const uint32_t w = octant_width(level), half = w / 2;
    return dim > half ? (dim - half + w - 1) / w : 0;
}

// Index along one axis of the H octant holding cell c at a level, or -1 if none does.
HSO_INLINE int32_t skewed_index(int32_t c, uint32_t level) {
    const int32_t half = int32_t(1) << (level - 1);
    return c < half ? -1 : (c - half) >> level;
}

// First cell (per axis) of H^level(i).
HSO_INLINE int32_t skewed_first_cell(int32_t i, uint32_t level) {
    return (i << level) + (int32_t(1) << (level - 1));
}

// Levels worth building: the requested count, but no higher than the first level whose single
// octant covers the longest axis.
HSO_INLINE uint32_t useful_levels(const uint32_t dims[3], uint32_t requested) {
    uint32_t longest = dims[0] > dims[1] ? dims[0] : dims[1];
    longest = longest > dims[2] ? longest : dims[2];
    uint32_t top = 1;
    while (top < requested && octant_width(top) < longest) ++top;
    return top;
}

// Dense x-fastest index of an octant in a level of n[0] x n[1] x n[2] octants.
HSO_INLINE uint64_t octant_linear(const uint32_t n[3], uint32_t i, uint32_t j, uint32_t k) {
    return uint64_t(i) + uint64_t(n[0]) * (uint64_t(j) + uint64_t(n[1]) * k);
}

}  // namespace hso
