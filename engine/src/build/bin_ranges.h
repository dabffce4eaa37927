// The transparency tables' primitives, shared by plain classification (transfer_function.cpp)
// and pre-integration (segment_table.cpp): which table nodes each 8-bit bin can read, and the
// 64 Kbit (lo, hi) range table built from a count of visible bins.
#pragma once

#include <cstdint>

#include "octree/octree.h"

namespace hso {

// The nodes of an n-node table over [window_lo, window_hi] that a float trilinear sample of any
// value in 8-bit bin b can read, interpolation included: first[b] .. last[b].
void bin_node_ranges(const Quantizer &q, float window_lo, float window_hi, uint32_t n, uint32_t first[256],
                     uint32_t last[256]);

// bits[(hi << 8 | lo) / 64] from bin_prefix (the transparency table TransparencyBits reads).
void fill_range_bits(const uint32_t *bin_prefix, uint64_t *bits);

inline bool range_transparent(const uint32_t *bin_prefix, RangeNode n) {
    return bin_prefix[n.hi + 1] == bin_prefix[n.lo];
}

}  // namespace hso
