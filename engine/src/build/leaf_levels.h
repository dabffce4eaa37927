// The leaves' transparent levels (HSO_RESUME_HIGHEST): per leaf of C (a level-1 octant, 2^3
// cells), the level of the largest transparent octant of C that holds it, 0 if the leaf itself is
// not transparent. A descendant of a transparent octant is transparent (its bins lie inside its
// parent's), so the octants of a leaf's ancestry that are transparent are exactly levels 1 .. that
// level: one byte says what testing the leaf and each ancestor in turn would find, and the
// traversal reads it in one load per lattice point instead of testing level by level.
//
// Rebuilt from the transparency bits (plain classification and label tables; pre-integration's
// segment table has its own bytes) at every transfer-function change, level by level from the
// top: every level's octants get the same byte (a parent's where it is transparent), so a level
// costs a copy of its parent's bytes and a node test where the parent is not transparent. The
// traversals read level 1's.
#pragma once

#include "arena/engine.h"

namespace hso {

// Into the region tf_leaf_levels (layout.h): a byte per octant of C, level by level, level 1
// first (the levels above are the build's own), then 4 zero bytes. With pre-integration also
// seg_leaf_levels, the same for transparency under the segment table (seg_range_bits: an octant
// whose values lie in one transparent interval).
void build_leaf_levels(Engine *e);

}  // namespace hso
