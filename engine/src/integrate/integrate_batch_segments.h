// Pre-integration across rays (the SIMD kernels): what integrate_batch.h does for points, for
// the segments of integrate_segments.h. Each lane walks its own ray's run: it samples the
// points k .. end - 1 that the pool (lane_rays.h, to_batch) derived from the run as Segments::start
// does, and each point is the back of the segment from the point before it, whose scalar the lane
// keeps (RayBatch::front) — from the kept RayAccum::back, or from the point it sampled last.
// Along one ray the W lanes are W points of one ray and a segment's front is the lane before it;
// here the front is the same lane's previous sample, and the W chains of composites run side by
// side.
//
// Each lane performs the along-ray mode's operations on its ray's segments in ray order: the
// same samples, the same classification (classify_segments, shared with Segments), shading
// at the back point with the ray's view, the same composite. So each ray gets the bits, the
// terminating point (a segment's front, kStopOffset = -1) and the counts the along-ray mode
// gives it. Shading is a run-time flag here (one loop per level and voxel type): a lane whose
// segment is visible waits there, classified, while the others go on, and the waiting lanes are
// shaded together (integrate_batch.h's deferred shading); without shading they are composited
// at once.
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "integrate/integrate_batch.h"
#include "integrate/integrate_segments.h"
#include "setup/ray_batch.h"

namespace hso {

template <class L, class T>
void integrate_batch_segments(const RenderSetup &rs, RayBatch &b) {
    static_assert(L::W <= RayBatch::kLanes, "RayBatch is too narrow for these lanes");
    constexpr int W = L::W;
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    const bool shade = rs.shade;
    const F step = L::set(rs.step), zero = L::set(0.0f), termination = L::set(rs.termination);
    F entry[3], dir[3], view[3], rgba[4];
    for (int a = 0; a < 3; ++a) {
        entry[a] = L::load(b.entry[a]);
        dir[a] = L::load(b.dir[a]);
        view[a] = L::load(b.view[a]);
    }
    for (int c = 0; c < 4; ++c) rgba[c] = L::load(b.rgba[c]);
    F front = L::load(b.front);
    I k = L::loadi(b.k), stop = L::seti(-1);
    const I end = L::loadi(b.end);
    const M lanes = L::mask_of(b.lanes);
    M fronted = L::mask_of(b.fronted), active = lanes & (k < end), terminated = active & !active;
    const int min_lanes = b.min_lanes > 1 ? int(b.min_lanes) : 1;
    // Visible segments wait to be shaded together (without shading, one at a time is together).
    const int together = shade ? W / 2 : 1;
    M waiting = active & !active;
    F wrgba[4] = {zero, zero, zero, zero};
    const auto position = [&](I kk, F p[3]) {
        const F t = to_float(kk) * step;
        for (int a = 0; a < 3; ++a) p[a] = entry[a] + dir[a] * t;
    };
    // k advances in every lane at every sample, waiting or not (a waiting lane goes back to the
    // point after its segment's back, `at`, once composited): so the next fetch waits on no
    // classification (integrate_batch.h's shaded loop does the same).
    I at = k;
    for (;;) {
        const M sampling = active & !waiting;
        const bool go = __builtin_popcount(bits(active)) >= min_lanes && bits(sampling) != 0;
        if (go) {
            F p[3];
            position(k, p);
            const F back = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]);
            alignas(64) float c[4][W];
            const uint32_t visible = classify_segments<L>(rs.segments, front, back, bits(sampling & fronted), c);
            front = select(sampling, back, front);  // a waiting lane's back is already its front
            fronted = fronted | sampling;
            const M live = L::mask_of(visible);
            if (visible) {
                for (int i = 0; i < 4; ++i) wrgba[i] = select(live, L::load(c[i]), wrgba[i]);
                at = select(live, k, at);
                waiting = waiting | live;
            }
            k = k + L::seti(1);
            active = active & (waiting | (k < end));
        }
        const int n = __builtin_popcount(bits(waiting));
        if (n > 0 && (!go || n >= together || bits(active & !waiting) == 0)) {
            if (shade) {
                F p[3];
                position(at, p);  // the segment's back
                shade_lanes_out_of_line<L, T>(rs, view, p, bits(waiting), wrgba);
            }
            // The segment ending at `at` stops its ray at its front, at - 1.
            composite_where<L>(waiting, wrgba, wrgba[3], termination, at - L::seti(1), rgba, stop, terminated, active);
            k = select(waiting, at + L::seti(1), k);
            active = active & (k < end);
            waiting = active & !active;
            continue;
        }
        if (!go) break;
    }
    for (int c = 0; c < 4; ++c) L::store(b.rgba[c], rgba[c]);
    L::store(b.front, front);
    L::storei(b.stop, stop);
    L::storei(b.k, k);
    b.fronted = bits(fronted);
    b.terminated = bits(terminated);
    b.done = bits(lanes & !active);
}

}  // namespace hso
