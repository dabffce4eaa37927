// The leaves' levels (HSO_RESUME_HIGHEST): per leaf of C (a level-1 octant, 2^3 cells), one
// byte (base/octree_index.h, kTransparent).
//
// A transparent leaf gets kTransparent | the level of the largest transparent octant of C that
// holds it. A descendant of a transparent octant is transparent (its bins lie inside its
// parent's), so the octants of a leaf's ancestry that are transparent are exactly levels 1 ..
// that level: one byte says what testing the leaf and each ancestor in turn would find, and the
// traversal reads it in one load per lattice point instead of testing level by level.
//
// A leaf that is not transparent gets the level of the largest octant holding it none of whose
// leaves is transparent (1: only the leaf itself). The level-by-level traversal would add every
// lattice point in such an octant to the run, leaf by leaf; HSO_RESUME_HIGHEST adds them (as
// many as the run has room for) in one step. Such octants nest too: an octant inside one has no
// transparent leaf either.
//
// Rebuilt from the transparency bits (plain classification and label tables; pre-integration's
// segment table has its own bytes) at every transfer-function change. Transparent levels level
// by level from the top: every level's octants get the same byte (a parent's where it is
// transparent), so a level costs a copy of its parent's bytes and a node test where the parent
// is not transparent. Then the octants without a transparent leaf, marked from level 2 up (an
// octant whose children all are), and their level handed down to the octants inside them. The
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
