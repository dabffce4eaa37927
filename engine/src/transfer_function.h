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

#include "engine.h"
#include "octree_index.h"

namespace hso {

hso_status validate_transfer_function(const hso_transfer_function_desc *tf);

// Copies a validated table into the engine and rebuilds the transparency tables. O(entries).
void store_transfer_function(Engine *e, const hso_transfer_function_desc *tf);

// Bakes colour and step-corrected opacity 1 - (1 - alpha)^step for a render step (cached).
void bake_for_step(Engine *e, float step);

inline bool range_transparent(const uint32_t *bin_prefix, RangeNode n) {
    return bin_prefix[n.hi + 1] == bin_prefix[n.lo];
}

// range_transparent() for every (lo, hi) pair, one bit each, 8 KiB: stays in L1.
struct TransparencyBits {
    const uint64_t *words;
    HSO_INLINE bool empty(RangeNode n) const {
        const uint32_t key = uint32_t(n.lo) | uint32_t(n.hi) << 8;
        return (words[key >> 6] >> (key & 63)) & 1u;
    }
};

// What classification of one sample needs; built per render from the baked table.
struct Classifier {
    const float *rgba;   // baked, 4 floats per entry
    int32_t last;        // entries - 1
    float lo, scale;     // table position = (s - lo) * scale

    // Colour (not premultiplied) and step-corrected opacity of scalar s.
    HSO_INLINE void classify(float s, float out[4]) const {
        float u = (s - lo) * scale;
        u = u > 0.0f ? u : 0.0f;
        u = u < float(last) ? u : float(last);
        const int32_t i = int32_t(u);
        const int32_t j = i < last ? i + 1 : i;
        const float f = u - float(i);
        const float *a = rgba + 4 * i, *b = rgba + 4 * j;
        for (int c = 0; c < 4; ++c) out[c] = a[c] + f * (b[c] - a[c]);
    }
};

Classifier make_classifier(const Engine &e);

}  // namespace hso
