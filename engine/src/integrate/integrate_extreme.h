// The projection integrator (HSO_MODE_MIP, HSO_MODE_MINIP; projection.h): what integrate.h does
// for compositing, for a ray's extreme. Each point of a run is sampled, clamped and put on the
// grid (project_sample); the ray's extreme follows the largest (smallest) of those, and the ray
// terminates at the first that reaches the end of the range, since nothing after it could
// change the pixel. When a run changed the extreme, its bound and pixel are settled once, at the run's end.
//
// Maximum and minimum are exact in any order, so the SIMD levels compare W lanes at once and
// reduce them only when some lane beats the extreme; the terminating lane is the first one at
// the end of the range, as the scalar loop finds it, and counters are the scalar loop's.
#pragma once

#include <cstdint>

#include "classify/projection.h"
#include "integrate/integrate.h"
#include "setup/kernel_types.h"

namespace hso {

template <class T, bool Maximum>
HSO_INLINE bool integrate_extreme_scalar(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                         WorkerCounters &counters, int64_t *stop) {
    const ExtremeSetup &x = rs.extreme;
    float e = acc.extreme;
    for (int64_t k = run.begin; k < run.end; ++k) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        ++counters.samples;
        const float c = project_sample(x, Maximum, sample_trilinear<T>(rs.volume, p));
        e = (Maximum ? c > e : c < e) ? c : e;
        if (c == x.end) {
            acc.extreme = e;
            settle_extreme(x, rs.classifier, Maximum, acc);
            *stop = k;
            return true;
        }
    }
    if (e != acc.extreme) {
        acc.extreme = e;
        settle_extreme(x, rs.classifier, Maximum, acc);
    }
    return false;
}

template <class L, class T, bool Maximum>
HSO_INLINE bool integrate_extreme_lanes(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                        WorkerCounters &counters, int64_t *stop) {
    using F = typename L::F;
    constexpr int W = L::W;
    const ExtremeSetup &x = rs.extreme;
    const F step = L::set(rs.step), lo = L::set(x.lo), hi = L::set(x.hi), grid = L::set(x.grid),
            inv_grid = L::set(x.inv_grid);
    float e = acc.extreme;
    for (int64_t k = run.begin; k < run.end; k += W) {
        const int lanes = run.end - k < W ? int(run.end - k) : W;
        const uint32_t live = (uint32_t(2) << (lanes - 1)) - 1;
        const F t = to_float(L::seti(int32_t(k)) + L::iota()) * step;
        F p[3];
        for (int a = 0; a < 3; ++a) p[a] = L::set(ray.entry[a]) + L::set(ray.dir[a]) * t;
        const F s = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]);
        F c;  // project_sample(), lane by lane
        if (Maximum) {
            c = select(s > lo, s, lo);
            c = select(c < hi, c, hi);
            c = floor(c * inv_grid) * grid;
        } else {
            c = select(s < hi, s, hi);
            c = select(c > lo, c, lo);
            c = ceil(c * inv_grid) * grid;
        }
        const uint32_t ends = bits(!(c != L::set(x.end))) & live;
        const uint32_t beats = bits(Maximum ? c > L::set(e) : c < L::set(e)) & live;
        if (ends) {  // the first lane at the end of the range terminates the ray
            const int j = __builtin_ctz(ends);
            counters.samples += uint64_t(j + 1);
            acc.extreme = x.end;
            settle_extreme(x, rs.classifier, Maximum, acc);
            *stop = k + j;
            return true;
        }
        counters.samples += uint64_t(lanes);
        if (beats) {
            alignas(64) float v[W];
            L::store(v, c);
            for (uint32_t m = beats; m; m &= m - 1) {
                const float vj = v[__builtin_ctz(m)];
                e = (Maximum ? vj > e : vj < e) ? vj : e;
            }
        }
    }
    if (e != acc.extreme) {
        acc.extreme = e;
        settle_extreme(x, rs.classifier, Maximum, acc);
    }
    return false;
}

// integrate_run() for projections: keeps the extreme of the points of `run`. Called through the
// kernel table (kernel.h), once per run.
template <class L, class T, bool Maximum>
bool integrate_extreme(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                       int64_t *stop) {
    if constexpr (L::W > 1) {
        if (run.end <= kMaxLaneIndex) return integrate_extreme_lanes<L, T, Maximum>(rs, ray, run, acc, counters, stop);
        // Longer rays borrow the scalar kernel's copy (the same bits), as integrate_segments does.
        return scalar_integrator(IntegratorKind::Extreme, voxel_kind_of<T>(), uint32_t(!Maximum))(
            rs, ray, run, acc, counters, stop);
    } else {
        return integrate_extreme_scalar<T, Maximum>(rs, ray, run, acc, counters, stop);
    }
}

}  // namespace hso
