// fill_extreme(): see extreme_setup.h.
#include "render/extreme_setup.h"

#include <algorithm>
#include <cmath>

namespace hso {

void fill_extreme(const Engine &e, bool maximum, ExtremeSetup *x) {
    // Integer voxels: the window, cut to just beyond the voxels' range (samples outside it cannot
    // occur, so the cut changes nothing but lets a ray stop at the largest value). A window
    // wholly beside the data collapses to the one end every sample clamps to. Float voxels keep
    // the window: an infinite voxel's samples lie beyond any finite range and classify as the
    // window's end entries.
    const float vmin = float(e.value_min), vmax = float(e.value_max);
    if (e.quantizer.is_float) {
        x->lo = e.tf.lo;
        x->hi = e.tf.hi;
    } else if (maximum) {
        x->hi = e.tf.hi < vmax ? e.tf.hi : vmax;
        x->lo = e.tf.lo > vmin - 1.0f ? e.tf.lo : vmin - 1.0f;
        x->lo = x->lo < x->hi ? x->lo : x->hi;
    } else {
        x->lo = e.tf.lo > vmin ? e.tf.lo : vmin;
        x->hi = e.tf.hi < vmax + 1.0f ? e.tf.hi : vmax + 1.0f;
        x->hi = x->hi > x->lo ? x->hi : x->lo;
    }
    // The worst rounding of a float trilinear sample at the voxels' magnitude (the bound
    // bin_node_ranges uses), and the grid: the smallest power of two above twice that, and
    // coarse enough that the window's ends divided by it stay far inside float range.
    const Quantizer &q = e.quantizer;
    const double rounding = q.magnitude() * std::ldexp(1.0, -20) + std::ldexp(1.0, q.is_float ? -120 : -40);
    int exponent;
    std::frexp(2.0 * rounding, &exponent);  // 2 * rounding < 2^exponent
    const double window = std::fabs(x->lo) > std::fabs(x->hi) ? std::fabs(x->lo) : std::fabs(x->hi);
    if (window > 0.0) exponent = std::max(exponent, std::ilogb(window) - 100);
    x->grid = float(std::ldexp(1.0, exponent));
    x->inv_grid = float(std::ldexp(1.0, -exponent));
    const double g = x->grid;
    const auto down = [g](double v) { return float(std::floor(v / g) * g); };
    const auto up = [g](double v) { return float(std::ceil(v / g) * g); };
    x->start = maximum ? down(x->lo) : up(x->hi);
    x->end = maximum ? down(x->hi) : up(x->lo);
    x->sign = maximum ? 1.0f : -1.0f;
    x->signed_lo = maximum ? x->lo : -x->hi;
    x->signed_hi = maximum ? x->hi : -x->lo;
    x->signed_end = x->sign * x->end;
    for (uint32_t b = 0; b < 256; ++b) {
        x->below[b] = down(q.highest(b) + rounding);
        x->above[b] = up(q.lowest(b) - rounding);
    }
    x->entries = e.at<const float>(e.layout.tf_source);
    x->last = int32_t(e.tf.entries) - 1;
}

}  // namespace hso
