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

// The segments [first, last) to composite for `run`, after those already done.
HSO_INLINE bool segment_span(const Ray &ray, Run run, const RayAccum &acc, int64_t *first, int64_t *last) {
    const int64_t before = run.begin - 1;
    *first = before > acc.next_segment ? before : acc.next_segment;
    *last = run.end < ray.count - 1 ? run.end : ray.count - 1;
    return *first < *last;
}

// The mode of segments (integrate_skeleton.h), W lattice points at a time: lane j samples point
// q + j, the back of segment q + j - 1, whose front is the lane before it (lane 0's, the last
// point of the previous W, or the scalar the last run kept). Without a kept scalar the walk
// starts at the run's first front, so that point's lane only supplies the next one's front.
// Segments are classified from their two ends lane by lane (position) and blended either as
// SegmentClassifier::blend does, one lane at a time (two 32-byte rows each), or with all W
// lanes' rows transposed twice (load_rows): a batch with at most W / 2 segments to composite
// takes the first, since the runs of a thin feature are a few points long (W / 2 measured best
// at both widths, on a thin shell and a translucent function), and one lane always does. Both
// give each lane the same bits. Shading is tested once per W points with a visible segment.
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
        if (!segment_span(ray, run, acc, &first, &last)) return false;
        back = L::set(acc.back);
        *q = acc.has_back && acc.next_segment == first ? first + 1 : first;
        *end = last + 1;
        return true;
    }

    HSO_INLINE uint32_t classify(int64_t q, const F p[3], uint32_t in) {
        const SegmentClassifier &sc = rs.segments;
        const F before = back;  // its last lane is lane 0's front
        back = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]);
        const uint32_t valid = q > first ? in : in & ~uint32_t(1);  // segment q + j - 1 in [first, last)
        const typename L::M valid_lanes = L::mask_of(valid);
        // Both ends' grid cells (0 .. n - 2) and weights in them, lane by lane.
        F u[2] = {(L::shift_in(before, back) - L::set(sc.lo)) * L::set(sc.scale), (back - L::set(sc.lo)) * L::set(sc.scale)};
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
        if (W == 1 || __builtin_popcount(valid) <= W / 2) {
            alignas(64) int32_t entries[W];
            alignas(64) float wf[W], wb[W];
            L::storei(entries, entry);
            L::store(wf, w[0]);
            L::store(wb, w[1]);
            uint32_t live = 0;
            for (uint32_t m = valid; m; m &= m - 1) {
                const int j = __builtin_ctz(m);
                float c[4];
                sc.blend(uint32_t(entries[j]), wf[j], wb[j], c);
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
            const F a = r0[c] + w[1] * (r0[4 + c] - r0[c]), b = r1[c] + w[1] * (r1[4 + c] - r1[c]);
            L::store(rgba[c], a + w[0] * (b - a));
        }
        return bits(L::load(rgba[3]) != L::set(0.0f)) & valid;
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
        acc.back = backs[last - (q - W)];
        acc.has_back = 1;
        acc.next_segment = last;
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
