// The one integrator skeleton: every mode's walk over the points of a run (integrate.h points,
// integrate_segments.h segments, integrate_labels.h labels, integrate_extreme.h projections).
// It owns what they share: the loop W lattice points at a time, the lanes' positions, which
// lanes lie in the run, compositing only when some lane is live, termination, the sample count
// up to the terminating lane, and the borrowed scalar copy for runs too long for int32 lanes.
// A mode supplies the rest (see integrate_with below); a new mode is one such struct, a file of
// its own, and an IntegratorKind value.
//
// L::W == 1 (scalar::Lanes) is the scalar reference: the same skeleton and the same mode, one
// point at a time. The SIMD levels compute W lanes with the same operations and composite the
// live ones one after the other in ray order, so every level produces the reference's bits and
// counts exactly its samples: a lane past the terminating point is computed but never counted.
#pragma once

#include <cstdint>

#include "base/counters.h"
#include "base/ray.h"
#include "base/run.h"
#include "setup/kernel_types.h"
#include "setup/render_setup.h"

namespace hso {

// Lattice indices of one run must fit the SIMD lanes' int32 arithmetic; longer rays (possible
// only with extreme anisotropy and tiny steps) take the scalar kernel's copy for that run.
constexpr int64_t kMaxLaneIndex = int64_t(1) << 30;

// lattice_position() of points k .. k + W - 1 of `ray`, one per lane: t = float(k) * step,
// p = entry + dir * t. One lane converts the int64 index itself, so it takes any run.
template <class L>
HSO_INLINE void lane_positions(const Ray &ray, int64_t k, typename L::F step, typename L::F p[3]) {
    typename L::F t;
    if constexpr (L::W == 1) t = L::set(float(k)) * step;
    else t = to_float(L::seti(int32_t(k)) + L::iota()) * step;
    for (int a = 0; a < 3; ++a) p[a] = L::set(ray.entry[a]) + L::set(ray.dir[a]) * t;
}

// One step of the walk: the W points at k (positions p, the lanes of `in` in the run) classified,
// shaded and composited by `mode`. The lane that terminated the ray, or -1.
template <class L, class Mode>
HSO_INLINE int integrate_step(Mode &&mode, int64_t k, const typename L::F p[3], uint32_t in) {
    const uint32_t live = mode.classify(k, p, in);
    if (live == 0) return -1;
    mode.shade(p, live);
    return mode.composite(live);
}

// The walk of one run by `Mode`, which provides (F = L::F):
//   Mode(rs, ray, acc)
//   bool start(Run run, int64_t *first, int64_t *end)    the lattice points [first, end) to
//       visit, lane j of the W at k being point k + j; false when the run needs none
//   uint32_t classify(int64_t k, const F p[3], uint32_t in)   samples the W points at p (the
//       lanes in `in` lie in the run) and returns the lanes with something to composite
//   void shade(const F p[3], uint32_t live)               lights them (or nothing)
//   int composite(uint32_t live)                          composites them in lane order: the
//       lane that terminated the ray, or -1
//   void finish(int64_t k)                                the run ended (k: past the last W)
//   static constexpr int kStopOffset                      lane j of the W at k terminates at
//       point k + j + kStopOffset (a segment stops at its front point)
// Counters: `samples` counts the run's points up to the terminating one.
template <class L, class Mode>
HSO_INLINE bool integrate_with(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                               WorkerCounters &counters, int64_t *stop) {
    constexpr int W = L::W;
    Mode mode(rs, ray, acc);
    int64_t k, end;
    if (mode.start(run, &k, &end)) {
        const typename L::F step = L::set(rs.step);
        for (; k < end; k += W) {
            const int lanes = end - k < W ? int(end - k) : W;
            typename L::F p[3];
            lane_positions<L>(ray, k, step, p);
            const int j = integrate_step<L>(mode, k, p, (uint32_t(2) << (lanes - 1)) - 1);
            if (j >= 0) {
                const int64_t s = k + j + Mode::kStopOffset;
                counters.samples += uint64_t(s >= run.begin ? s - run.begin + 1 : 0);
                *stop = s;
                return true;
            }
        }
        mode.finish(k);
    }
    counters.samples += uint64_t(run.end - run.begin);
    return false;
}

// A kernel table entry: `Mode` at lanes L, or the scalar kernel's copy of it (by kind and voxel
// type; the same bits) for a run too long for the lanes, rare enough not to carry one more copy
// in every SIMD kernel.
template <class L, class Mode>
HSO_INLINE bool integrate_or_borrow(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                    WorkerCounters &counters, int64_t *stop) {
    if constexpr (L::W > 1) {
        if (run.end > kMaxLaneIndex)
            return scalar_integrator(Mode::kKind, rs.volume.kind)(
                rs, ray, run, acc, counters, stop);
    }
    return integrate_with<L, Mode>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
