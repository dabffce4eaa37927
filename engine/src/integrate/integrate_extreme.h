// The projection integrator (HSO_MODE_MIP, HSO_MODE_MINIP; projection.h): what integrate.h does
// for compositing, for a ray's extreme. Each point of a run is sampled, clamped and put on the
// grid; the ray's extreme follows the largest (smallest) of those, and the ray
// terminates at the first that reaches the end of the range, since nothing after it could
// change the pixel. When a run changed the extreme, its bound and pixel are settled once, at the run's end.
//
// Maximum and minimum are exact in any order, so the lanes are compared at once and reduced only
// when some lane beats the extreme; the terminating lane is the first one at the end of the
// range, as one lane at a time finds it.
#pragma once

#include <cstdint>

#include "classify/projection.h"
#include "integrate/integrate.h"
#include "setup/kernel_types.h"

namespace hso {

// The mode of projections (integrate_skeleton.h). A MinIP is the MIP of the negated samples:
// negation is exact and reverses every comparison (ties and NaN included), ceil(x) = -floor(-x),
// and the clamp of -s to [-hi, -lo] is the negated clamp of s to [lo, hi], NaN going to the end
// that never wins. So one loop serves both: the samples, the range and the extreme are taken
// times `sign` (1 for MIP, -1 for MinIP), the MIP's selects do the rest (projection.h), and
// the extreme is given back times `sign`: the same bits as a loop of MinIP's own.
// The lanes that beat the ray's extreme, or reach the end of the range, are the live ones; the
// first at the end terminates the ray, the others fold into the extreme, which is settled once
// per run that changed it.
template <class L, class T>
struct Extreme {
    static constexpr IntegratorKind kKind = IntegratorKind::Extreme;
    static constexpr int kStopOffset = 0;
    using F = typename L::F;
    const RenderSetup &rs;
    RayAccum &acc;
    const bool maximum;
    const float sign;
    const float lo, hi, end;  // the range and the extreme that ends a ray, times sign
    float e;                  // the extreme so far, times sign
    F c;                      // the W points projected, times sign
    uint32_t ends;            // the lanes at the end of the range

    HSO_INLINE Extreme(const RenderSetup &s, const Ray &, RayAccum &a)
        : rs(s), acc(a), maximum(s.projection == Projection::Maximum), sign(s.extreme.sign), lo(s.extreme.signed_lo),
          hi(s.extreme.signed_hi), end(s.extreme.signed_end), e(sign * a.extreme) {}
    HSO_INLINE bool start(Run run, int64_t *first, int64_t *end_) const {
        *first = run.begin;
        *end_ = run.end;
        return true;
    }
    HSO_INLINE uint32_t classify(int64_t, const F p[3], uint32_t in) {
        const F s = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]) * L::set(sign);
        // project_sample: clamped to [lo, hi] (NaN to lo), rounded down onto the grid.
        c = select(s > L::set(lo), s, L::set(lo));
        c = select(c < L::set(hi), c, L::set(hi));
        c = floor(c * L::set(rs.extreme.inv_grid)) * L::set(rs.extreme.grid);
        ends = bits(!(c != L::set(end))) & in;
        return ends | (bits(c > L::set(e)) & in);
    }
    HSO_INLINE void shade(const F *, uint32_t) const {}
    HSO_INLINE int composite(uint32_t live) {
        if (ends) {  // the first lane at the end of the range terminates the ray
            acc.extreme = rs.extreme.end;
            settle_extreme(rs.extreme, rs.classifier, maximum, acc);
            return __builtin_ctz(ends);
        }
        alignas(64) float v[L::W];
        L::store(v, c);
        for (uint32_t m = live; m; m &= m - 1) {
            const float vj = v[__builtin_ctz(m)];
            e = vj > e ? vj : e;
        }
        return -1;
    }
    HSO_INLINE void finish(int64_t) {
        if (sign * e != acc.extreme) {
            acc.extreme = sign * e;
            settle_extreme(rs.extreme, rs.classifier, maximum, acc);
        }
    }
};

// integrate_run() for projections: keeps the extreme of the points of `run`. Called through the
// kernel table (kernel.h), once per run.
template <class L, class T>
bool integrate_extreme(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                       int64_t *stop) {
    return integrate_or_borrow<L, Extreme<L, T>>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
