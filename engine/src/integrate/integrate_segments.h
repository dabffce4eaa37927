// The pre-integrated integrator (hso_render_desc.preintegrate): what integrate.h does for
// points, for the segments between them. Segment k joins lattice points k and k + 1; it is
// classified from their two scalars (classify_segment.h), lit by the gradient at point k + 1,
// and composited front to back; a ray of n points has segments 0 .. n - 2.
//
// A run [begin, end) of points the traversal found visible touches segments begin - 1 .. end - 1:
// the one reaching into it from the skipped point before it, its own, and the one leaving it to
// the point after it. Every other segment has both ends at consecutive skipped points, which
// the traversals keep in one transparent interval of values (segment_table.h), so it is
// exactly zero.
// The mode composites each touched segment once (RayAccum::next_segment remembers where
// the ray's last run stopped, so runs that meet do not count their shared segment twice) and
// keeps the scalar at the last point it read, so the next run need not read it again.
//
// Counters are the point integrator's: `samples` counts the run's points, never the skipped
// neighbours read for the end segments; a ray terminated by segment k stops at point k (its
// front), so samples + skipped == lattice_points as without pre-integration.
#pragma once

#include <cstdint>

#include "classify/classify_segment.h"
#include "integrate/integrate.h"
#include "setup/kernel_types.h"

namespace hso {

// The blend of the SIMD lanes set in `valid` (entry: i * n + j of each lane's front and back
// cells, wf and wb: the weights in them) into rgba[c][j]: the lanes with something to composite
// (opacity not 0). Either as SegmentClassifier::blend does, one lane at a time (two 32-byte rows
// each), or with all W lanes' rows transposed twice (load_rows): at most W / 2 segments take the
// first, since the runs of a thin feature are a few points long (W / 2 measured best at both
// widths, on a thin shell and a translucent function). Both give each lane SegmentClassifier::
// blend's bits, which the scalar loop calls itself (classify_segments).
template <class L>
HSO_INLINE uint32_t blend_segment_lanes(const SegmentClassifier &sc, typename L::I entry, typename L::F wf,
                                        typename L::F wb, uint32_t valid, float (&rgba)[4][L::W]) {
    using F = typename L::F;
    constexpr int W = L::W;
    if (__builtin_popcount(valid) <= W / 2) {
        alignas(64) int32_t entries[W];
        alignas(64) float f[W], b[W];
        L::storei(entries, entry);
        L::store(f, wf);
        L::store(b, wb);
        uint32_t live = 0;
        for (uint32_t m = valid; m; m &= m - 1) {
            const int j = __builtin_ctz(m);
            float c[4];
            sc.blend(uint32_t(entries[j]), f[j], b[j], c);
            for (int i = 0; i < 4; ++i) rgba[i][j] = c[i];
            live |= uint32_t(c[3] != 0.0f) << j;
        }
        return live;
    }
    alignas(64) int32_t index0[W], index1[W];
    L::storei(index0, entry);
    L::storei(index1, entry + L::seti(sc.n));
    F r0[2 * kSegmentEntryFloats], r1[2 * kSegmentEntryFloats];  // entries (i, j), (i, j + 1)
    L::template load_rows<kSegmentEntryFloats>(sc.rows, index0, r0);
    L::template load_rows<kSegmentEntryFloats>(sc.rows, index1, r1);
    for (int c = 0; c < 4; ++c) {
        const F a = r0[c] + wb * (r0[4 + c] - r0[c]), b = r1[c] + wb * (r1[4 + c] - r1[c]);
        L::store(rgba[c], a + wf * (b - a));
    }
    return bits(L::load(rgba[3]) != L::set(0.0f)) & valid;
}

// blend_segment_lanes() out of line at the SIMD levels: one copy per level for both integrators
// and every voxel type (it reads scalars, whatever type they were sampled from). Inline in the
// 8 segment integrators of each level, libhso.a's .text was 440,210 bytes, over its budget of
// 431,565; out of line 430,102.
template <class L>
HSO_NOINLINE uint32_t blend_segment_lanes_out_of_line(const SegmentClassifier &sc, typename L::I entry,
                                                      typename L::F wf, typename L::F wb, uint32_t valid,
                                                      float (&rgba)[4][L::W]) {
    return blend_segment_lanes<L>(sc, entry, wf, wb, valid, rgba);
}

// The segments of the lanes set in `valid`, lane j running from scalar front[j] to back[j],
// classified into rgba[c][j]: the lanes with something to composite. The integrator along one ray
// (Segments) and the one across rays (integrate_batch_segments.h) both classify through it, so
// they give each segment the same bits. Both ends' grid cells and weights lane by lane, inline,
// and where every segment lies between invisible nodes nothing more (the common case in sparse
// data: no call); else the blend (out of line at the SIMD levels; in the scalar loop one
// SegmentClassifier::blend: 4.9% fewer instructions per composited sample in none_pre.scalar
// than through blend_segment_lanes' arrays).
template <class L>
HSO_INLINE uint32_t classify_segments(const SegmentClassifier &sc, typename L::F front, typename L::F back,
                                      uint32_t valid, float (&rgba)[4][L::W]) {
    using F = typename L::F;
    using I = typename L::I;
    const typename L::M valid_lanes = L::mask_of(valid);
    F u[2] = {(front - L::set(sc.lo)) * L::set(sc.scale), (back - L::set(sc.lo)) * L::set(sc.scale)};
    I cell[2];
    F w[2];
    for (int e = 0; e < 2; ++e) {
        u[e] = min(max(u[e], L::set(0.0f)), L::set(sc.last_f));
        cell[e] = min(truncate(u[e]), L::seti(sc.n - 2));
        w[e] = u[e] - to_float(cell[e]);
    }
    const I lo = select(valid_lanes, min(cell[0], cell[1]), L::seti(sc.n));
    const I hi = select(valid_lanes, max(cell[0], cell[1]), L::seti(0));
    if (sc.nodes_transparent(reduce_min(lo), reduce_max(hi) + 1)) return 0;  // every segment is 0
    const I entry = cell[0] * L::seti(sc.n) + cell[1];
    if constexpr (L::W == 1) {  // one segment, blended as blend_segment_lanes would
        if (!valid) return 0;
        alignas(4) int32_t e;
        float f, b, c[4];
        L::storei(&e, entry);
        L::store(&f, w[0]);
        L::store(&b, w[1]);
        sc.blend(uint32_t(e), f, b, c);
        for (int i = 0; i < 4; ++i) rgba[i][0] = c[i];
        return c[3] != 0.0f;
    } else {
        return blend_segment_lanes_out_of_line<L>(sc, entry, w[0], w[1], valid, rgba);
    }
}

// The mode of segments (integrate_skeleton.h), W lattice points at a time: lane j samples point
// q + j, the back of segment q + j - 1, whose front is the lane before it (lane 0's, the last
// point of the previous W, or the scalar the last run kept). Without a kept scalar the walk
// starts at the run's first front, so that point's lane only supplies the next one's front.
// Segments are classified by classify_segments. Shading is tested once per W points with a
// visible segment.
template <class L, class T>
struct Segments {
    static constexpr IntegratorKind kKind = IntegratorKind::Segments;
    static constexpr int kStopOffset = -1;  // segment k stops the ray at its front, point k
    static constexpr int W = L::W;
    using F = typename L::F;
    using I = typename L::I;
    const RenderSetup &rs;
    const Ray &ray;
    RayAccum &acc;
    int64_t first, last;
    F back;                          // the last W points' scalars: lane W - 1 fronts the next W
    alignas(64) float rgba[4][W];    // the lanes' classified colour and opacity

    HSO_INLINE Segments(const RenderSetup &s, const Ray &r, RayAccum &a) : rs(s), ray(r), acc(a) {}

    // Points q .. last: their segments q - 1 .. last - 1 cover [first, last).
    HSO_INLINE bool start(Run run, int64_t *q, int64_t *end) {
        bool fronted;
        if (!segment_walk(ray, run, acc, &first, &last, &fronted)) return false;
        back = L::set(acc.back);
        *q = fronted ? first + 1 : first;
        *end = last + 1;
        return true;
    }

    HSO_INLINE uint32_t classify(int64_t q, const F p[3], uint32_t in) {
        const F before = back;  // its last lane is lane 0's front
        back = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]);
        const uint32_t valid = q > first ? in : in & ~uint32_t(1);  // segment q + j - 1 in [first, last)
        return classify_segments<L>(rs.segments, L::shift_in(before, back), back, valid, rgba);
    }

    HSO_INLINE void shade(const F p[3], uint32_t live) {
        if (!rs.shade) return;
        F rgb[3] = {L::load(rgba[0]), L::load(rgba[1]), L::load(rgba[2])};
        shade_along_ray<L, T>(rs, ray, p, live, rgb);  // lit by the gradient at the back
        for (int i = 0; i < 3; ++i) L::store(rgba[i], rgb[i]);
    }

    HSO_INLINE int composite(uint32_t live) {
        for (uint32_t m = live; m; m &= m - 1) {
            const int j = W == 1 ? 0 : __builtin_ctz(m);
            const float c[3] = {rgba[0][j], rgba[1][j], rgba[2][j]};
            if (hso::composite(rs, c, rgba[3][j], acc)) return j;
        }
        return -1;
    }

    // The walk ran past `last` by W - 1 - (last - q_final) points; the scalar at `last` is lane
    // last - q_final of the final W (q = q_final + W).
    HSO_INLINE void finish(int64_t q) {
        alignas(64) float backs[W];
        L::store(backs, back);
        keep_back(acc, last, backs[last - (q - W)]);
    }
};

// integrate_run() for segments: composites the segments `run` touches (see above), shaded if
// rs.shade. Called through the kernel table (kernel.h), once per run.
template <class L, class T>
bool integrate_segments(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                        int64_t *stop) {
    return integrate_or_borrow<L, Segments<L, T>>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
