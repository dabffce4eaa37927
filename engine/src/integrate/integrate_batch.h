// integrate_run() across rays: each lane samples its own ray's run, one point per lane and
// iteration, and composites it into its own accumulator (the SIMD kernels' plain classification
// only; ray_batch.h says how the runs arrive). Along one ray, compositing is a serial chain of
// three float operations per visible sample whatever the lane width; across rays the W chains
// run side by side, so a visible sample costs what a dense one does.
//
// Each lane performs integrate_sample()'s operations on its ray's points in ray order, so each
// ray gets the bits and the terminating point the scalar reference gives it. A lane whose run
// ends or whose ray terminates stops; the batch runs until fewer than b.min_lanes lanes sample
// (ray_batch.h), and b.k says where each lane not done stopped (the next point it has not
// composited).
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "setup/ray_batch.h"

namespace hso {

// composite() in the lanes of m, each into its own ray's rgba: w = (1 - opacity) * alpha,
// colour += w * c, opacity += w. A lane whose opacity reaches `termination` stops its ray at
// point `at` (stop), counts as terminated and leaves `active`. Both batches across rays (this
// file's and integrate_batch_segments.h's) composite with it.
template <class L>
HSO_INLINE void composite_where(typename L::M m, const typename L::F c[3], typename L::F alpha,
                                typename L::F termination, typename L::I at, typename L::F rgba[4],
                                typename L::I &stop, typename L::M &terminated, typename L::M &active) {
    const typename L::F w = (L::set(1.0f) - rgba[3]) * alpha;
    for (int i = 0; i < 3; ++i) rgba[i] = select(m, rgba[i] + w * c[i], rgba[i]);
    rgba[3] = select(m, rgba[3] + w, rgba[3]);
    const typename L::M done = m & (rgba[3] >= termination);
    stop = select(done, at, stop);
    terminated = terminated | done;
    active = active & !done;
}

template <class L, class T, bool Shade>
void integrate_batch(const RenderSetup &rs, RayBatch &b) {
    static_assert(L::W <= RayBatch::kLanes, "RayBatch is too narrow for these lanes");
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    const F step = L::set(rs.step), zero = L::set(0.0f), termination = L::set(rs.termination);
    F entry[3], dir[3], view[3], rgba[4];
    for (int a = 0; a < 3; ++a) {
        entry[a] = L::load(b.entry[a]);
        dir[a] = L::load(b.dir[a]);
        if (Shade) view[a] = L::load(b.view[a]);
    }
    for (int c = 0; c < 4; ++c) rgba[c] = L::load(b.rgba[c]);
    I k = L::loadi(b.k), stop = L::seti(-1);
    const I end = L::loadi(b.end);
    const M lanes = L::mask_of(b.lanes);
    M active = lanes & (k < end), terminated = active & !active;
    const int min_lanes = b.min_lanes > 1 ? int(b.min_lanes) : 1;
    // lattice_position() of point kk in every lane.
    const auto position = [&](I kk, F p[3]) {
        const F t = to_float(kk) * step;
        for (int a = 0; a < 3; ++a) p[a] = entry[a] + dir[a] * t;
    };
    if constexpr (!Shade) {
        // A lane's point advances while its run lasts, whether or not its ray has terminated (a
        // terminated lane is out of `active`, its stop kept, its k unused): so the next point's
        // fetch does not wait on this point's compositing.
        M running = active;
        while (__builtin_popcount(bits(active)) >= min_lanes) {
            F p[3];
            position(k, p);
            const ClassifiedLanes<L> cl =
                classify_lanes<L, false>(rs.classifier, sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]));
            const M live = active & (cl.alpha != zero);
            if (bits(live)) composite_where<L>(live, cl.rgb, cl.alpha, termination, k, rgba, stop, terminated, active);
            k = increment_where(running, k);
            running = running & (k < end);
            active = active & running;
        }
    } else {
        // Shading costs six samples a lane whatever the number of lanes it is done for, and at any
        // point few lanes are visible. So a lane whose point is visible waits there, classified,
        // while the others go on; once kShadeTogether lanes wait (or no other lane can go on)
        // they are shaded together and composited. Each lane still takes its own points in order.
        // k advances in every lane at every sample, waiting or not (a waiting lane goes back to
        // the point after its visible one, `at`, once composited): so the next fetch waits on no
        // classification.
        constexpr int kShadeTogether = L::W / 2;
        M waiting = active & !active;
        F wrgb[3] = {zero, zero, zero}, walpha = zero;
        I at = k;
        for (;;) {
            const M sampling = active & !waiting;
            const bool go = __builtin_popcount(bits(active)) >= min_lanes && bits(sampling) != 0;
            if (go) {
                F p[3];
                position(k, p);
                const ClassifiedLanes<L> cl =
                    classify_lanes<L, false>(rs.classifier, sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]));
                const M live = sampling & (cl.alpha != zero);
                if (bits(live)) {
                    for (int c = 0; c < 3; ++c) wrgb[c] = select(live, cl.rgb[c], wrgb[c]);
                    walpha = select(live, cl.alpha, walpha);
                    at = select(live, k, at);
                    waiting = waiting | live;
                }
                k = k + L::seti(1);
                active = active & (waiting | (k < end));
            }
            const int n = __builtin_popcount(bits(waiting));
            if (n > 0 && (!go || n >= kShadeTogether || bits(active & !waiting) == 0)) {
                F p[3];
                position(at, p);
                shade_live_lanes<L, T>(rs, view, p, bits(waiting), wrgb);
                composite_where<L>(waiting, wrgb, walpha, termination, at, rgba, stop, terminated, active);
                k = select(waiting, at + L::seti(1), k);
                active = active & (k < end);
                waiting = active & !active;
                continue;
            }
            if (!go) break;
        }
    }
    for (int c = 0; c < 4; ++c) L::store(b.rgba[c], rgba[c]);
    L::storei(b.stop, stop);
    L::storei(b.k, k);
    b.terminated = bits(terminated);
    b.done = bits(lanes & !active);
}

}  // namespace hso
