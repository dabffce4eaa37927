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
// The integrator composites each touched segment once (RayAccum::next_segment remembers where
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

// The scalar at lattice point k, or the one the last run kept there.
template <class T>
HSO_INLINE float front_scalar(const RenderSetup &rs, const Ray &ray, const RayAccum &acc, int64_t k) {
    if (acc.has_back && acc.next_segment == k) return acc.back;
    float p[3];
    lattice_position(ray, k, rs.step, p);
    return sample_trilinear<T>(rs.volume, p);
}

// Ray is terminated by segment k of `run`: the points of the run up to k are its samples.
HSO_INLINE bool segment_terminates(Run run, int64_t k, WorkerCounters &counters, int64_t *stop) {
    counters.samples += uint64_t(k >= run.begin ? k - run.begin + 1 : 0);
    *stop = k;
    return true;
}

// The scalar reference: one segment at a time.
template <class T>
HSO_INLINE bool integrate_segments_scalar(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                          WorkerCounters &counters, int64_t *stop) {
    const bool shade = rs.shade;
    int64_t first, last;
    if (!segment_span(ray, run, acc, &first, &last)) {
        counters.samples += uint64_t(run.end - run.begin);
        return false;
    }
    float front = front_scalar<T>(rs, ray, acc, first);
    for (int64_t k = first; k < last; ++k) {
        float p[3];
        lattice_position(ray, k + 1, rs.step, p);
        const float back = sample_trilinear<T>(rs.volume, p);
        float c[4];
        rs.segments.classify(front, back, c);
        front = back;
        if (c[3] == 0.0f) continue;  // contributes exactly nothing
        if (shade) {
            float specular;
            const float f = shade_factor_and_specular<T>(rs, ray.view, p, &specular);
            for (int i = 0; i < 3; ++i) c[i] = lit(c[i], f, specular);
        }
        if (composite(rs, c, c[3], acc)) return segment_terminates(run, k, counters, stop);
    }
    acc.back = front;
    acc.has_back = 1;
    acc.next_segment = last;
    counters.samples += uint64_t(run.end - run.begin);
    return false;
}

// W lattice points at a time: lane j samples point q + j, the back of segment q + j - 1, whose
// front is the lane before it (lane 0's, the last point of the previous W, or the scalar the
// last run kept). Without a kept scalar the first W points start at the run's first front, so
// its lane 0 only supplies lane 1's front. A batch with at most W / 2 segments to composite
// blends their entries lane by lane (SegmentClassifier::blend, two 32-byte rows each) instead
// of transposing all W lanes' rows twice (load_rows): the runs of a thin feature are a few
// points long. (W / 2 measured best at both widths, on a thin shell and a translucent
// function.) Both give each lane the scalar reference's bits. Shading is tested once per W
// points with a visible segment (a flag, as in integrate_lanes()).
template <class L, class T>
HSO_INLINE bool integrate_segments_lanes(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                         WorkerCounters &counters, int64_t *stop) {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    constexpr int W = L::W;
    int64_t first, last;
    if (!segment_span(ray, run, acc, &first, &last)) {
        counters.samples += uint64_t(run.end - run.begin);
        return false;
    }
    const SegmentClassifier &sc = rs.segments;
    const bool shade = rs.shade;
    const F step = L::set(rs.step);
    F back = L::set(acc.back);  // lane W - 1: the front of the next W points' lane 0
    int64_t q = acc.has_back && acc.next_segment == first ? first + 1 : first;
    for (; q <= last; q += W) {
        const F t = to_float(L::seti(int32_t(q)) + L::iota()) * step;
        F p[3];
        for (int a = 0; a < 3; ++a) p[a] = L::set(ray.entry[a]) + L::set(ray.dir[a]) * t;
        const F before = back;  // its last lane is lane 0's front
        back = sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]);
        // Lanes whose segment q + j - 1 lies in [first, last).
        const int lane_lo = q > first ? 0 : 1;
        const int lane_end = last - q + 1 < W ? int(last - q + 1) : W;
        const M in = L::lanes_below(lane_end) & !L::lanes_below(lane_lo);
        // SegmentClassifier::position() of both ends, lane by lane.
        F u[2] = {(L::shift_in(before, back) - L::set(sc.lo)) * L::set(sc.scale), (back - L::set(sc.lo)) * L::set(sc.scale)};
        I cell[2];
        F w[2];
        for (int e = 0; e < 2; ++e) {
            u[e] = min(max(u[e], L::set(0.0f)), L::set(sc.last_f));
            cell[e] = min(truncate(u[e]), L::seti(sc.n - 2));
            w[e] = u[e] - to_float(cell[e]);
        }
        const I lo = select(in, min(cell[0], cell[1]), L::seti(sc.n)), hi = select(in, max(cell[0], cell[1]), L::seti(0));
        if (sc.nodes_transparent(reduce_min(lo), reduce_max(hi) + 1)) continue;  // every segment is 0
        const uint32_t valid = bits(in);
        const I entry = cell[0] * L::seti(sc.n) + cell[1];
        alignas(64) float rgba[4][W];  // the lanes' classified colour and opacity
        uint32_t live = 0;
        if (__builtin_popcount(valid) <= W / 2) {
            alignas(64) int32_t entries[W];
            alignas(64) float wf[W], wb[W];
            L::storei(entries, entry);
            L::store(wf, w[0]);
            L::store(wb, w[1]);
            for (uint32_t m = valid; m; m &= m - 1) {
                const int j = __builtin_ctz(m);
                float c[4];
                sc.blend(uint32_t(entries[j]), wf[j], wb[j], c);
                for (int i = 0; i < 4; ++i) rgba[i][j] = c[i];
                live |= uint32_t(c[3] != 0.0f) << j;
            }
        } else {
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
            live = bits(L::load(rgba[3]) != L::set(0.0f)) & valid;
        }
        if (live == 0) continue;
        if (shade) {
            F rgb[3] = {L::load(rgba[0]), L::load(rgba[1]), L::load(rgba[2])};
            shade_ray_lanes<L, T>(rs, ray, p, live, rgb);
            for (int i = 0; i < 3; ++i) L::store(rgba[i], rgb[i]);
        }
        for (uint32_t m = live; m; m &= m - 1) {
            const int j = __builtin_ctz(m);
            const float c[3] = {rgba[0][j], rgba[1][j], rgba[2][j]};
            if (composite(rs, c, rgba[3][j], acc)) return segment_terminates(run, q + j - 1, counters, stop);
        }
    }
    // The loop ran past `last` by W - 1 - (last - q_final) points; the scalar at `last` is
    // lane last - q_final of the final W.
    alignas(64) float backs[W];
    L::store(backs, back);
    acc.back = backs[last - (q - W)];
    acc.has_back = 1;
    acc.next_segment = last;
    counters.samples += uint64_t(run.end - run.begin);
    return false;
}

// integrate_run() for segments: composites the segments `run` touches (see above), shaded if
// rs.shade. Called through the kernel table (kernel.h), once per run.
template <class L, class T>
bool integrate_segments(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                        int64_t *stop) {
    if constexpr (L::W > 1) {
        if (run.end <= kMaxLaneIndex) return integrate_segments_lanes<L, T>(rs, ray, run, acc, counters, stop);
        // Longer rays borrow the scalar kernel's copy (the same bits), as integrate_run() does.
        return scalar_integrator(IntegratorKind::Segments, voxel_kind_of<T>(), 0)(rs, ray, run, acc, counters, stop);
    } else {
        return integrate_segments_scalar<T>(rs, ray, run, acc, counters, stop);
    }
}

}  // namespace hso
