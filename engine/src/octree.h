// The octrees as the traversals see them: 2-byte min/max nodes over 8-bit bins of the value
// domain, one dense level per octant width, and the one-load test "is this node transparent
// under the current transfer function". Built by octree_build.cpp; the index math is in
// octree_index.h.
#pragma once

#include <cmath>
#include <cstdint>

#include "octree_index.h"

namespace hso {

// A min/max pair over the 8-bit quantised value domain (see Quantizer).
struct RangeNode {
    uint8_t lo, hi;
};
static_assert(sizeof(RangeNode) == 2 && alignof(RangeNode) == 1, "RangeNode must stay 2 bytes");

// Maps voxel values onto 256 bins so octants can store 8-bit ranges of any voxel type.
// bin(v) = floor((v - base) * 256 / span): bin q holds [base + q span/256, base + (q+1) span/256).
// A node stores bin(min) and bin(max), so its bins always cover every value it holds (min
// rounded down, max rounded to the bin containing it). uint8 data uses base 0, span 256: bins
// are the values themselves.
struct Quantizer {
    int32_t base;
    uint32_t span;  // >= 1
    uint8_t bin(int32_t v) const { return uint8_t((uint32_t(v - base) * 256u) / span); }
    // Lower edge of bin q in voxel units (q = 256 gives the upper edge of the last bin).
    double edge(uint32_t q) const { return double(base) + double(q) * double(span) / 256.0; }
    // The smallest and largest voxel value bin q can hold (voxel values are integers; an empty
    // bin has highest < lowest). Both grow with q.
    double lowest(uint32_t q) const { return std::ceil(edge(q)); }
    double highest(uint32_t q) const { return std::ceil(edge(q + 1)) - 1.0; }
};

// One level of C or H: n[0] x n[1] x n[2] nodes, x fastest, and the level's distance template.
struct OctreeLevel {
    const RangeNode *nodes;
    uint32_t n[3];
    const uint16_t *distance_template;   // chamfer units, indexed by cell within the octant
};

// "Every value in [lo, hi] has zero opacity" for every (lo, hi) pair, one bit each (8 KiB, so
// it stays in L1); rebuilt from the transfer function, never from the voxels.
struct TransparencyBits {
    const uint64_t *words;
    HSO_INLINE bool empty(RangeNode n) const {
        const uint32_t key = uint32_t(n.lo) | uint32_t(n.hi) << 8;
        return (words[key >> 6] >> (key & 63)) & 1u;
    }
};

}  // namespace hso
