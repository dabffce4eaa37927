// Projections: see projection.h. Compiled once, for baseline x86-64: every SIMD kernel calls
// this copy, so the pixel of an extreme is the same bits at every level.
#include "classify/projection.h"

namespace hso {

void settle_extreme(const ExtremeSetup &x, const Classifier &cl, bool maximum, RayAccum &acc) {
    // Both tables grow with q: binary search for the number of bins that pass.
    int32_t lo = 0, hi = 256;
    while (lo < hi) {
        const int32_t mid = (lo + hi) >> 1;
        if (maximum ? x.below[mid] <= acc.extreme : !(x.above[mid] >= acc.extreme))
            lo = mid + 1;
        else
            hi = mid;
    }
    acc.bound = maximum ? lo - 1 : lo;
    // An extreme at the end of the range before any sample (a range of one value): nothing may
    // be skipped, so the first sample ends the ray as it does without skipping. (Once a ray is
    // below the end, everything it skips lies below its extreme, so below the end too.)
    if (acc.extreme == x.end) acc.bound = maximum ? -1 : 256;
    float f;
    const int32_t i = cl.position(acc.extreme, &f);
    const float *a = x.entries + 4 * i, *b = i < x.last ? a + 4 : a;
    float c[4];
    for (int k = 0; k < 4; ++k) c[k] = a[k] + f * (b[k] - a[k]);
    acc.rgba[0] = c[0] * c[3];
    acc.rgba[1] = c[1] * c[3];
    acc.rgba[2] = c[2] * c[3];
    acc.rgba[3] = c[3];
}

}  // namespace hso
