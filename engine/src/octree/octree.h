// The octrees as the traversals see them: 2-byte min/max nodes over 8-bit bins of the value
// domain, one dense level per octant width, and the one-load test "is this node transparent
// under the current transfer function". Built by octree_build.cpp; the index math is in
// octree_index.h.
#pragma once

#include <cmath>
#include <cstdint>

#include "base/lanes_scalar.h"
#include "base/octree_index.h"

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
//
// float32 data (is_float): bins 1 .. 254 split [fbase, fbase + fspan] (the finite voxels' range;
// a span of 0 counts as 1) evenly in double arithmetic; bin 0 stands for the samples classified
// at the table's first entry whatever the window (NaN, -inf) and bin 255 for those at its last
// (+inf), so a node of finite values never shares a bin with them. float_range.h says which
// bins a node of float voxels holds.
struct Quantizer {
    int32_t base = 0;
    uint32_t span = 256;  // >= 1, at most 65536
    bool is_float = false;
    double fbase = 0.0, fspan = 1.0, fscale = 254.0;  // fscale = 254 / fspan
    uint8_t bin(int32_t v) const { return uint8_t((uint32_t(v - base) * 256u) / span); }
    // A finite float voxel's bin, 1 .. 254.
    uint8_t bin_float(float v) const {
        const double u = (double(v) - fbase) * fscale;
        return u <= 0.0 ? uint8_t(1) : (u >= 253.0 ? uint8_t(254) : uint8_t(1 + uint32_t(u)));
    }
    // Lower edge of bin q in voxel units (q = 256 gives the upper edge of the last bin; float:
    // q = 1 .. 255, the edges of bins 1 .. 254).
    double edge(uint32_t q) const {
        if (is_float) return fbase + double(q - 1) * fspan / 254.0;
        return double(base) + double(q) * double(span) / 256.0;
    }
    // The smallest and largest sample value a node whose range starts (ends) at bin q can
    // give, before the blend's rounding (projection.h): integers, the whole values of the bin
    // (an empty bin has highest < lowest); float, the bin's edges, -inf for bin 0 (NaN and
    // -inf) and +inf for bin 255. Both grow with q.
    double lowest(uint32_t q) const {
        if (is_float) return q == 0 ? -HUGE_VAL : (q == 255 ? HUGE_VAL : edge(q));
        return std::ceil(edge(q));
    }
    double highest(uint32_t q) const {
        if (is_float) return q == 0 ? -HUGE_VAL : (q == 255 ? HUGE_VAL : edge(q + 1));
        return std::ceil(edge(q + 1)) - 1.0;
    }
    // The largest magnitude of the finite values the bins span.
    double magnitude() const {
        const double lo = std::fabs(is_float ? edge(1) : edge(0)), hi = std::fabs(is_float ? edge(255) : edge(256));
        return lo > hi ? lo : hi;
    }
};

// Quantizer::bin() for integer voxels without its integer division, which the builders pay per
// leaf and per cell: n = (v - base) * 256 < 2^24 and span <= 2^16, so n / span lies within 2^-43
// of n * (1 / span) in double, and is an integer or at least 1 / span >= 2^-16 from one; adding
// 2^-30 before truncating lifts an exact quotient that the product left just below it, and moves
// no other past an integer. The same bins, bit for bit (octree_structure_test checks it against
// bin() over whole value ranges).
struct BinDivider {
    int32_t base;
    double inv_span;
    explicit BinDivider(const Quantizer &q) : base(q.base), inv_span(1.0 / double(q.span)) {}
    uint8_t operator()(int32_t v) const {
        return uint8_t(uint32_t(double(uint32_t(v - base) * 256u) * inv_span + 0x1p-30));
    }
};

// One level of C or H: n[0] x n[1] x n[2] nodes, x fastest, and the level's distance template.
struct OctreeLevel {
    const RangeNode *nodes;
    uint32_t n[3];
    const uint16_t *distance_template;   // chamfer units, indexed by cell within the octant
};

// The node tests as lane bodies on a node's key lo | hi << 8 (the SIMD traversals gather W
// keys; the scalar code runs them on scalar::Lanes):
// transparent_key: bit `key` of the transparency bits below, read as little-endian 32-bit words.
template <class L>
HSO_INLINE typename L::M transparent_key(const uint64_t *words, typename L::I key) {
    const typename L::I word = L::gather(words, shift_right_logical(key, 5) * L::seti(4));
    return (shift_right_logical(word, key & L::seti(31)) & L::seti(1)) == L::seti(1);
}

// beaten_key, for projections: the node cannot beat the ray's extreme, whose bin bound is b
// (projection.h): MIP hi <= b, MinIP lo >= b, as 255 - lo <= 255 - b; `limit` is b or 255 - b.
template <class L>
HSO_INLINE typename L::M beaten_key(bool maximum, typename L::I key, typename L::I limit) {
    const typename L::I bin = maximum ? shift_right_logical(key, 8) : L::seti(255) - (key & L::seti(0xff));
    return !(bin > limit);
}

HSO_INLINE int32_t node_key(RangeNode n) { return int32_t(n.lo) | int32_t(n.hi) << 8; }

// "Every value in [lo, hi] has zero opacity" for every (lo, hi) pair, one bit each (8 KiB, so
// it stays in L1); rebuilt from the transfer function, never from the voxels.
struct TransparencyBits {
    const uint64_t *words;
    HSO_INLINE bool empty(RangeNode n) const {
        return bits(transparent_key<scalar::Lanes>(words, scalar::si{node_key(n)})) != 0;
    }
};

}  // namespace hso
