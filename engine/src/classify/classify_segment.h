// Pre-integrated classification (hso_render_desc.preintegrate): the segment between two
// consecutive lattice points, from the pair of their scalars, through the segment table that
// segment_table.cpp builds per transfer function and step.
//
// The table is over a grid of n <= kSegmentNodes scalars spanning the transfer function's
// window. Entry (i, j), 4 floats at i * n + j, is the colour (not premultiplied) and opacity of
// a segment whose scalar runs linearly from node i to node j over one step. A segment (front,
// back) is the bilinear blend of entries (i, j), (i, j + 1), (i + 1, j), (i + 1, j + 1): two
// reads of 8 consecutive floats, entries (i, j) and (i, j + 1) and the same one row of the
// grid on, like two samples of the plain table (whose rows hold the difference to the next
// entry instead; b - a is the same float subtraction either way). 16 bytes an entry keep the
// table at 1 MiB, inside this CPU's L2.
//
// Zeros are exact: an entry is exactly 0 when every node from i to j is invisible (no
// extinction in it or in the cells between them), and a blend of such entries is exactly 0,
// which is what lets the accelerators skip (segment_table.h).
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "classify/classify.h"

namespace hso {

constexpr uint32_t kSegmentNodes = 256;
constexpr uint32_t kSegmentEntryFloats = 4;
// Transparent intervals whose first bins the engine keeps for the SIMD traversals (render_setup.h).
constexpr uint32_t kSegmentIntervalStarts = 4;

struct SegmentClassifier {
    const float *rows;    // kSegmentEntryFloats per entry, n * n entries
    int32_t n;            // grid nodes, 2 .. kSegmentNodes
    float last_f;         // float(n - 1)
    float lo, scale;      // grid position = (s - lo) * scale, clamped to [0, n - 1]; its cell: 0 .. n - 2
    // Visible nodes below node m (m = 0 .. n). Rows between nodes first .. last are all zero
    // when none of those nodes is visible.
    const uint32_t *node_prefix;

    HSO_INLINE bool nodes_transparent(int32_t first, int32_t last) const {
        return node_prefix[last + 1] == node_prefix[first];
    }

    // The blend of entries (i, j) .. (i + 1, j + 1) around `entry` = i * n + j, with the
    // weights of the front (ff) and the back (fb) in their cells.
    HSO_INLINE void blend(uint32_t entry, float ff, float fb, float out[4]) const {
        const float *r0 = rows + kSegmentEntryFloats * entry;
        const float *r1 = r0 + kSegmentEntryFloats * uint32_t(n);
        for (int c = 0; c < 4; ++c) {
            const float a = r0[c] + fb * (r0[4 + c] - r0[c]), b = r1[c] + fb * (r1[4 + c] - r1[c]);
            out[c] = a + ff * (b - a);
        }
    }
};

}  // namespace hso
