// HSO_ACCEL_OCTREE and HSO_ACCEL_HALF_SKEWED: the paper's ray traversal (its Table 1, Fig. 3),
// as a source of runs (run.h).
//
// At a lattice point, at the current level, test the conventional octant C and (with Skewed)
// the half-skewed octant H that hold the point:
//   case 1  C empty,     H not empty   leap to C's boundary
//   case 2  C not empty, H empty       leap to H's boundary
//   case 3  C empty,     H empty       leap by the farther of the two
//   case 4  neither empty              descend one level (at the leaf level: a visible leaf)
// The leap length comes from the distance template (Exact = false) or from the ray's exit
// distance out of the octant box (Exact = true). Both lengths depend only on geometry, so H's
// node is read only when H's leap would be the longer one: the same choices as testing both,
// with fewer memory reads. After a leap the ray resumes at the level hso_resume names.
//
// A visible leaf's lattice points join the run being built; the run is handed to the sampler
// when the next octant is empty (that leap waits until the run has been sampled, so a ray that
// terminates inside the run never leaps past its end) or when it holds kRunPoints points.
//
// With pre-integration (rs.interval_of_bin), a point whose empty octant lies in another
// transparent interval of values than the point skipped just before it is not leapt over but
// joins the run as a point of its own: the two points' segment may cross visible values
// (segment_table.h), so the integrator must composite it. Transparent octants that touch share
// voxels, so they are always in the same interval: this happens only where the ray passed a
// visible octant without a lattice point in it.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <climits>

#include "base/counters.h"
#include "base/octree_index.h"
#include "base/run.h"
#include "octree/leap.h"
#include "setup/render_setup.h"

namespace hso {

// Whether the traversal may skip node n: transparent under the transfer function (composite),
// or unable to beat the ray's extreme, whose bin bound is `bound` (projections, projection.h).
// A bound of kNoBound marks compositing, so one compare picks the test.
constexpr int32_t kNoBound = INT32_MIN;
HSO_INLINE bool skippable(const RenderSetup &rs, RangeNode n, int32_t bound) {
    if (bound == kNoBound) return rs.transparent.empty(n);
    return rs.projection == Projection::Maximum ? int32_t(n.hi) <= bound : int32_t(n.lo) >= bound;
}

// Octant tests, each counted as one node visit; *node (if given) receives the node read.
HSO_INLINE bool conventional_empty(const RenderSetup &rs, const int32_t c[3], uint32_t level, int32_t bound,
                                   WorkerCounters &counters, RangeNode *node = nullptr) {
    const OctreeLevel &l = rs.conventional[level];
    ++counters.node_visits;
    const RangeNode n =
        l.nodes[octant_linear(l.n, uint32_t(c[0] >> level), uint32_t(c[1] >> level), uint32_t(c[2] >> level))];
    if (node) *node = n;
    return skippable(rs, n, bound);
}

// The H octant holding cell c at a level >= 2: false if there is none (cells in the first
// half-octant of an axis); otherwise its index and first cells.
HSO_INLINE bool skewed_octant(const int32_t c[3], uint32_t level, uint32_t index[3], int32_t first[3]) {
    for (int a = 0; a < 3; ++a) {
        const int32_t i = skewed_index(c[a], level);
        if (i < 0) return false;
        index[a] = uint32_t(i);
        first[a] = skewed_first_cell(i, level);
    }
    return true;
}

HSO_INLINE bool skewed_empty(const RenderSetup &rs, const uint32_t index[3], uint32_t level, int32_t bound,
                             WorkerCounters &counters, RangeNode *node) {
    const OctreeLevel &l = rs.skewed[level];
    ++counters.node_visits;
    *node = l.nodes[octant_linear(l.n, index[0], index[1], index[2])];
    return skippable(rs, *node, bound);
}

// How far (reference voxels, margin deducted) the ray may travel from p, which lies in cell c,
// before it could leave the octant whose cells start at `first` at this level.
template <bool Exact>
HSO_INLINE float octant_reach(const RenderSetup &rs, const LeapRay &lr, const OctreeLevel &lv,
                              const float p[3], const int32_t c[3], const int32_t first[3],
                              uint32_t level) {
    if (Exact) {
        // The ray's exit from the octant box, branch-free: the face it leaves through is the
        // upper one where it moves up. A face on the volume's side is no boundary (every
        // position beyond it still maps to this octant's cells: cell_of clamps), so it moves to
        // "far". An axis the ray does not move along adds +inf. Per axis:
        //   face = first + w * upper
        //   at   = face <= 0 ? -far : (face >= dim ? far : float(face))
        //   gap  = (at - p) * sign - margin
        //   t_a  = max(gap, 0) * inv_abs_dir + never,   reach = min over the axes.
        // The three axes go through the SSE lanes with the same float operations (the minimum
        // of values that are never NaN or -0 does not depend on the order).
        const int32_t w = int32_t(octant_width(level));
#if defined(__SSE2__)
        const __m128i upper = _mm_load_si128(reinterpret_cast<const __m128i *>(lr.upper));
        const __m128i face = _mm_add_epi32(_mm_setr_epi32(first[0], first[1], first[2], 0),
                                           _mm_and_si128(_mm_sub_epi32(_mm_setzero_si128(), upper), _mm_set1_epi32(w)));
        const __m128i low = _mm_cmplt_epi32(face, _mm_set1_epi32(1));             // face <= 0
        const __m128i dim = _mm_load_si128(reinterpret_cast<const __m128i *>(rs.volume.dim));
        const __m128i high = _mm_cmpgt_epi32(face, _mm_sub_epi32(dim, _mm_set1_epi32(1)));  // face >= dim
        __m128 at = _mm_cvtepi32_ps(face);
        at = _mm_or_ps(_mm_andnot_ps(_mm_castsi128_ps(high), at), _mm_and_ps(_mm_castsi128_ps(high), _mm_set1_ps(kFarFace)));
        at = _mm_or_ps(_mm_andnot_ps(_mm_castsi128_ps(low), at), _mm_and_ps(_mm_castsi128_ps(low), _mm_set1_ps(-kFarFace)));
        const __m128 gap = _mm_sub_ps(_mm_mul_ps(_mm_sub_ps(at, _mm_setr_ps(p[0], p[1], p[2], 0.0f)), _mm_load_ps(lr.sign)),
                                      _mm_set1_ps(rs.margin));
        const __m128 ta = _mm_add_ps(_mm_mul_ps(_mm_max_ps(gap, _mm_setzero_ps()), _mm_load_ps(lr.inv_abs_dir)),
                                     _mm_load_ps(lr.never));
        const __m128 m = _mm_min_ps(ta, _mm_shuffle_ps(ta, ta, _MM_SHUFFLE(1, 0, 3, 2)));
        return _mm_cvtss_f32(_mm_min_ss(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1))));
#else
        float t = __builtin_inff();
        for (int a = 0; a < 3; ++a) {
            const int32_t face = first[a] + w * lr.upper[a];
            const float at = face <= 0 ? -kFarFace : (face >= rs.volume.dim[a] ? kFarFace : float(face));
            const float gap = (at - p[a]) * lr.sign[a] - rs.margin;
            const float ta = (gap > 0.0f ? gap : 0.0f) * lr.inv_abs_dir[a] + lr.never[a];
            t = ta < t ? ta : t;
        }
        return t;
#endif
    }
    // The paper's template: chamfer distance from the cell to the octant's boundary, in tenths
    // of a cell. A cube of that half-width around p lies in the octant.
    const uint16_t *dt = lv.distance_template;
    uint16_t d = dt[c[0] - first[0]];
    d = dt[c[1] - first[1]] < d ? dt[c[1] - first[1]] : d;
    d = dt[c[2] - first[2]] < d ? dt[c[2] - first[2]] : d;
    const float reach = float(d) * 0.1f - rs.margin;
    return reach > 0.0f ? reach * lr.inv_max_abs : 0.0f;
}

// Projections = false: compositing only, the bound a constant kNoBound, so the loop is exactly
// the compositing one (a runtime choice in it cost the scalar traversal 5% more instructions,
// tests/engine/cost); true: any mode, the bound read from the ray's accumulator.
template <bool Skewed, bool Exact, bool Projections = false>
struct OctreeRuns {
    const RenderSetup &rs;
    const Ray &ray;
    const RayAccum &acc;  // projections: the skip bound follows the ray's extreme
    const bool composite;
    const LeapRay lr;
    uint32_t level;
    int64_t k;
    float pending_reach = -1.0f;  // >= 0: an empty octant found after the last run, not yet leapt
    int32_t skipped_interval = -1;  // pre-integration: the interval of the point before k, if skipped

    HSO_INLINE OctreeRuns(const RenderSetup &setup, const Ray &r, const RayAccum &a)
        : rs(setup), ray(r), acc(a), composite(setup.projection == Projection::Composite),
          lr(make_leap_ray(r, setup.step)), level(setup.top), k(r.first) {}

    HSO_INLINE bool next(Run &run, WorkerCounters &counters) {
        if (pending_reach >= 0.0f) {
            leap(pending_reach, counters);
            pending_reach = -1.0f;
        }
        const uint32_t top = rs.top;
        const int32_t *dim = rs.volume.dim;
        int64_t begin = -1;
        while (k < ray.end) {
            float p[3];
            lattice_position(ray, k, rs.step, p);
            const int32_t c[3] = {cell_of(p[0], dim[0]), cell_of(p[1], dim[1]), cell_of(p[2], dim[2])};
            float reach = -1.0f;  // >= 0 once an empty octant to leap over is found
            RangeNode empty_node{0, 0};
            const int32_t bound = Projections && !composite ? acc.bound : kNoBound;
            for (;;) {
                reach = -1.0f;
                if (conventional_empty(rs, c, level, bound, counters, &empty_node)) {
                    if (rs.resume == HSO_RESUME_CLIMB)
                        while (level < top && conventional_empty(rs, c, level + 1, bound, counters)) {
                            ++level;
                            ++counters.shifts_up;
                        }
                    const int32_t first[3] = {(c[0] >> level) << level, (c[1] >> level) << level,
                                              (c[2] >> level) << level};
                    reach = octant_reach<Exact>(rs, lr, rs.conventional[level], p, c, first, level);
                }
                uint32_t h_index[3];
                int32_t h_first[3];
                if (Skewed && level >= 2 && skewed_octant(c, level, h_index, h_first)) {
                    // Cases 1-3: take the farther leap. H's reach needs no memory, so its node is
                    // read only when H could beat what C already offers.
                    const float h_reach = octant_reach<Exact>(rs, lr, rs.skewed[level], p, c, h_first, level);
                    RangeNode h_node;
                    if (h_reach > reach && skewed_empty(rs, h_index, level, bound, counters, &h_node)) {
                        reach = h_reach;
                        empty_node = h_node;
                    }
                }
                if (reach >= 0.0f || level == 1) break;
                --level;  // case 4 above the leaves: descend
                ++counters.shifts_down;
            }
            if (reach >= 0.0f && rs.interval_of_bin) {
                const int32_t interval = rs.interval_of_bin[empty_node.lo];
                if (skipped_interval >= 0 && interval != skipped_interval) {  // sample this point
                    if (begin < 0) begin = k;
                    ++k;
                    skipped_interval = -1;
                    if (k - begin >= kRunPoints) break;
                    continue;
                }
                skipped_interval = interval;
            }
            if (reach >= 0.0f) {
                if (begin >= 0) {  // the run ends here; leap once it has been sampled
                    pending_reach = reach;
                    run = Run{begin, k};
                    return true;
                }
                leap(reach, counters);
                continue;
            }
            // A visible leaf: every lattice point it holds joins the run, without probing each.
            // (Stopping short of its far face is harmless: the next point is probed.)
            const int32_t first[3] = {c[0] & ~1, c[1] & ~1, c[2] & ~1};
            const float leaf = octant_reach<true>(rs, lr, rs.conventional[1], p, c, first, 1);
            skipped_interval = -1;
            if (begin < 0) begin = k;
            k += leap_points(lr, leaf, k, ray.end);
            if (rs.resume == HSO_RESUME_TOP) {
                counters.shifts_up += top - level;
                level = top;
            }
            if (k - begin >= kRunPoints) break;
        }
        if (begin < 0) return false;
        run = Run{begin, k};
        return true;
    }

   private:
    HSO_INLINE void leap(float reach, WorkerCounters &counters) {
        const int64_t n = leap_points(lr, reach, k, ray.end);
        k += n;
        ++counters.leaps;
        counters.skipped += uint64_t(n);
        if (rs.resume == HSO_RESUME_TOP) {
            counters.shifts_up += rs.top - level;
            level = rs.top;
        } else if (rs.resume == HSO_RESUME_UP_ONE && level < rs.top) {
            ++level;
            ++counters.shifts_up;
        }
    }
};

}  // namespace hso
