// The transfer function: the caller's RGBA table over a scalar window, the per-step baked copy
// the renderer classifies samples with, and the transparency table the octrees consult.
//
// Transparency: 8-bit bin q (see Quantizer) is "transparent" when no value in it, widened by the
// worst rounding a float trilinear sample can add, reaches a table entry with opacity > 0
// (including the entries linear interpolation blends in). bin_prefix[q] counts the
// non-transparent bins below q, so a node's range [lo, hi] is fully transparent exactly when
// bin_prefix[hi + 1] == bin_prefix[lo]: O(1), and no octree depends on the transfer function.
#pragma once

#include <cstdint>

#include "arena/engine.h"
#include "classify/classify.h"
#include "octree/octree.h"

namespace hso {

hso_status validate_transfer_function(const hso_transfer_function_desc *tf);

// Copies a validated table into the engine and rebuilds the transparency tables. O(entries).
void store_transfer_function(Engine *e, const hso_transfer_function_desc *tf);

// Bakes colour and step-corrected opacity 1 - (1 - alpha)^step for a render step (cached), as
// the table rows classify.h describes.
void bake_for_step(Engine *e, float step);

// The nodes of an n-node table over [window_lo, window_hi] that a float trilinear sample of any
// value in 8-bit bin b can read, interpolation included: first[b] .. last[b].
void bin_node_ranges(const Quantizer &q, float window_lo, float window_hi, uint32_t n, uint32_t first[256],
                     uint32_t last[256]);

// bits[(hi << 8 | lo) / 64] from bin_prefix (the transparency table TransparencyBits reads).
void fill_range_bits(const uint32_t *bin_prefix, uint64_t *bits);

inline bool range_transparent(const uint32_t *bin_prefix, RangeNode n) {
    return bin_prefix[n.hi + 1] == bin_prefix[n.lo];
}

Classifier make_classifier(const Engine &e);

}  // namespace hso
