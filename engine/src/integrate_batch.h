// integrate_run() across rays: each lane samples its own ray's run, one point per lane and
// iteration, and composites it into its own accumulator (the SIMD kernels' plain classification
// only; ray_batch.h says how the runs arrive). Along one ray, compositing is a serial chain of
// three float operations per visible sample whatever the lane width; across rays the W chains
// run side by side, so a visible sample costs what a dense one does.
//
// Each lane performs integrate_sample()'s operations on its ray's points in ray order, so each
// ray gets the bits and the terminating point the scalar reference gives it. A lane whose run
// ends or whose ray terminates stops; the batch runs until fewer than b.min_lanes lanes sample
// (ray_batch.h), and b.k says where each lane stopped.
#pragma once

#include <cstdint>

#include "integrate.h"
#include "ray_batch.h"

namespace hso {

template <class L, class T, bool Shade>
void integrate_batch(const RenderSetup &rs, RayBatch &b) {
    static_assert(L::W <= RayBatch::kLanes, "RayBatch is too narrow for these lanes");
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    const F step = L::set(rs.step), one = L::set(1.0f), zero = L::set(0.0f), termination = L::set(rs.termination);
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
    while (__builtin_popcount(bits(active)) >= min_lanes) {
        // lattice_position(), then integrate_sample() in every lane.
        const F t = to_float(k) * step;
        F p[3];
        for (int a = 0; a < 3; ++a) p[a] = entry[a] + dir[a] * t;
        ClassifiedLanes<L> cl =
            classify_lanes<L>(rs.classifier, sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]));
        const M live = active & (cl.alpha != zero);
        if (bits(live)) {
            if (Shade) shade_live_lanes<L, T>(rs, view, p, bits(live), cl.rgb);
            // composite(): w = (1 - opacity) * alpha, colour += w * c, opacity += w.
            const F w = (one - rgba[3]) * cl.alpha;
            for (int c = 0; c < 3; ++c) rgba[c] = select(live, rgba[c] + w * cl.rgb[c], rgba[c]);
            rgba[3] = select(live, rgba[3] + w, rgba[3]);
            const M done = live & (rgba[3] >= termination);
            stop = select(done, k, stop);
            terminated = terminated | done;
            active = active & !done;
        }
        k = increment_where(active, k);
        active = active & (k < end);
    }
    for (int c = 0; c < 4; ++c) L::store(b.rgba[c], rgba[c]);
    L::storei(b.stop, stop);
    L::storei(b.k, k);
    b.terminated = bits(terminated);
    b.done = bits(lanes & !active);
}

}  // namespace hso
