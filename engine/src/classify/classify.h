// Post-interpolative classification: a sample's scalar to colour and step-corrected opacity,
// through the baked transfer-function table (transfer_function.cpp bakes it per step).
//
// The table has 8 floats per entry: the entry's (r, g, b, alpha) and its difference to the next
// entry (0 for the last). Linear interpolation a + f * (b - a) then needs one 32-byte row per
// sample, and because b - a is the same float subtraction wherever it is done, baking it changes
// no bit. Every SIMD level reads the same rows (classify_lanes in the kernels).
#pragma once

#include <cstdint>

#include "base/compiler.h"

namespace hso {

constexpr uint32_t kTableRowFloats = 8;

struct Classifier {
    const float *rows;   // baked, kTableRowFloats per entry, 32-byte aligned
    int32_t last;        // entries - 1
    float last_f;        // float(last)
    float lo, scale;     // table position = (s - lo) * scale
    // Entries with opacity > 0 below entry i (i = 0 .. last + 1). Rows i .. j blend entries
    // i .. j + 1 only, so if those all have opacity 0, so does every sample in those rows (their
    // baked opacity is exactly +-0, and a + f * (b - a) of zeros is zero).
    const uint32_t *opaque_prefix;

    HSO_INLINE bool rows_transparent(int32_t first, int32_t last_row) const {
        const int32_t end = last_row + 2 < last + 1 ? last_row + 2 : last + 1;
        return opaque_prefix[end] == opaque_prefix[first];
    }

    // The table row a scalar falls in and the blend weight within it.
    HSO_INLINE int32_t position(float s, float *f) const {
        float u = (s - lo) * scale;
        u = u > 0.0f ? u : 0.0f;
        u = u < last_f ? u : last_f;
        const int32_t i = int32_t(u);
        *f = u - float(i);
        return i;
    }
    // Colour (not premultiplied) and step-corrected opacity of scalar s.
    HSO_INLINE void classify(float s, float out[4]) const {
        float f;
        const float *row = rows + kTableRowFloats * uint32_t(position(s, &f));
        for (int c = 0; c < 4; ++c) out[c] = row[c] + f * row[4 + c];
    }
};

}  // namespace hso
