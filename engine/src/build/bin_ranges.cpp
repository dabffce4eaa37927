// bin_node_ranges() and fill_range_bits(): see bin_ranges.h.
#include "build/bin_ranges.h"

#include <cmath>

namespace hso {

void bin_node_ranges(const Quantizer &q, float window_lo, float window_hi, uint32_t n, uint32_t first[256],
                     uint32_t last[256]) {
    // Bin b spans voxel values [edge(b), edge(b + 1)). A float trilinear sample of values in
    // [min, max] can stray a few ulps outside; widen by delta to cover that, and by a little
    // in table positions to cover the rounding of (s - lo) * scale.
    const uint32_t b0 = q.is_float ? 1 : 0, b1 = q.is_float ? 255 : 256;  // bins with a value range
    const double magnitude = std::fabs(q.edge(b0)) > std::fabs(q.edge(b1)) ? std::fabs(q.edge(b0))
                                                                         : std::fabs(q.edge(b1));
    // (Three nested lerps stray at most about 15 * 2^-24 of the magnitude; for float voxels the
    // absolute part only has to cover subnormal rounding, so it must not swamp tiny ranges.)
    const double delta = magnitude * std::ldexp(1.0, -20) + (q.is_float ? std::ldexp(1.0, -120) : 1e-6);
    const double lo = window_lo, scale = double(n - 1) / (double(window_hi) - lo);
    const double top = double(n - 1);
    auto position = [&](double s) {
        const double u = (s - lo) * scale;
        return u < 0.0 ? 0.0 : (u > top ? top : u);
    };
    // The classifier computes s - lo in float. In a window wider than FLT_MAX that overflows to
    // +inf for the samples above FLT_MAX + lo, well below window_hi, and they take the last row
    // (fuzz_render, CI stop 36). Float rounds to +inf from 2^128 - 2^103 up; the margin keeps
    // the test on the safe side of the double difference's rounding. A bin that may reach the
    // overflow then reaches the last row; its lower end keeps its double position (overflow only
    // raises a position).
    const double overflows = (0x1p128 - 0x1p103) * (1.0 - 0x1p-40);
    for (uint32_t b = b0; b < b1; ++b) {
        const double s1 = q.edge(b + 1) + delta;
        const double u0 = position(q.edge(b) - delta), u1 = s1 - lo >= overflows ? top : position(s1);
        const double f = std::floor(u0 - 1e-3), end = std::ceil(u1 + 1e-3);
        first[b] = f < 0.0 ? 0u : uint32_t(f);
        last[b] = end > top ? n - 1 : uint32_t(end);
    }
    // float32: bin 0 holds the NaN and -inf samples, which read row 0 (entries 0 and 1), bin 255
    // the +inf ones, which read the last row (float_range.h).
    if (q.is_float) {
        first[0] = 0;
        last[0] = n > 1 ? 1 : 0;
        first[255] = n > 1 ? n - 2 : 0;
        last[255] = n - 1;
    }
}

void fill_range_bits(const uint32_t *bin_prefix, uint64_t *bits) {
    for (uint32_t word = 0; word < 1024; ++word) {
        uint64_t w = 0;
        for (uint32_t bit = 0; bit < 64; ++bit) {
            const uint32_t key = word * 64 + bit, lo = key & 255, hi = key >> 8;
            const bool empty = lo <= hi && range_transparent(bin_prefix, RangeNode{uint8_t(lo), uint8_t(hi)});
            w |= uint64_t(empty) << bit;
        }
        bits[word] = w;
    }
}

}  // namespace hso
