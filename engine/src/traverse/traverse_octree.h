// HSO_ACCEL_OCTREE and HSO_ACCEL_HALF_SKEWED: the paper's ray traversal (its Table 1, Fig. 3),
// as a source of runs (run.h).
//
// At a lattice point, at the current level, test the conventional octant C and (on the
// half-skewed octree) the half-skewed octant H that hold the point:
//   case 1  C empty,     H not empty   leap to C's boundary
//   case 2  C not empty, H empty       leap to H's boundary
//   case 3  C empty,     H empty       leap by the farther of the two
//   case 4  neither empty              descend one level (at the leaf level: a visible leaf)
// The leap length comes from the distance template (HSO_LEAP_TEMPLATE) or from the ray's exit
// distance out of the octant box (HSO_LEAP_EXACT). Both lengths depend only on geometry, so H's
// node is read only when H's leap would be the longer one: the same choices as testing both,
// with fewer memory reads. After a leap the ray resumes at the level hso_resume names.
//
// A visible leaf's lattice points join the run being built; the run is handed to the sampler
// when the next octant is empty (that leap waits until the run has been sampled, so a ray that
// terminates inside the run never leaps past its end) or when it holds kRunPoints points
// (later_run_points after the ray's first run, run.h).
//
// With pre-integration (rs.interval_of_bin), a point whose empty octant lies in another
// transparent interval of values than the point skipped just before it is not leapt over but
// joins the run as a point of its own: the two points' segment may cross visible values
// (segment_table.h), so the integrator must composite it. Transparent octants that touch share
// voxels, so they are always in the same interval: this happens only where the ray passed a
// visible octant without a lattice point in it.
#pragma once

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
    const bool maximum = rs.projection == Projection::Maximum;
    return bits(beaten_key<scalar::Lanes>(maximum, scalar::si{node_key(n)}, scalar::si{maximum ? bound : 255 - bound}));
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

// The first cells of the C octant at `level` that holds cell c.
struct OctantFirst {
    int32_t cell[3];
    HSO_INLINE OctantFirst(const int32_t c[3], uint32_t level)
        : cell{(c[0] >> level) << level, (c[1] >> level) << level, (c[2] >> level) << level} {}
};

HSO_INLINE bool skewed_empty(const RenderSetup &rs, const uint32_t index[3], uint32_t level, int32_t bound,
                             WorkerCounters &counters, RangeNode *node) {
    const OctreeLevel &l = rs.skewed[level];
    ++counters.node_visits;
    *node = l.nodes[octant_linear(l.n, index[0], index[1], index[2])];
    return skippable(rs, *node, bound);
}

// How far (reference voxels, margin deducted) the ray may travel from p, which lies in cell c,
// before it could leave the octant whose cells start at `first` at this level: the exit from
// the octant box (Exact) or the paper's distance template. The lane bodies of leap.h at W = 1.
template <bool Exact>
HSO_INLINE float octant_reach(const RenderSetup &rs, const LeapRay &lr, const OctreeLevel &lv,
                              const float p[3], const int32_t c[3], const int32_t first[3],
                              uint32_t level) {
    if (Exact) {
        const int32_t w = int32_t(octant_width(level));
#if defined(__SSE2__)
        // axis_exit with the three axes in SSE lanes, then their minimum (a third of the
        // instructions of three scalar passes: the scalar instruction budget).
        const __m128i upper = _mm_load_si128(reinterpret_cast<const __m128i *>(lr.upper));
        const axes::I face{_mm_add_epi32(_mm_setr_epi32(first[0], first[1], first[2], 0),
                                         _mm_and_si128(_mm_sub_epi32(_mm_setzero_si128(), upper), _mm_set1_epi32(w)))};
        const __m128i dim = _mm_load_si128(reinterpret_cast<const __m128i *>(rs.volume.dim));
        const axes::F ta = axis_exit<axes::Lanes>(face, axes::I{_mm_sub_epi32(dim, _mm_set1_epi32(1))},
                                                  axes::F{_mm_setr_ps(p[0], p[1], p[2], 0.0f)}, axes::F{_mm_load_ps(lr.sign)},
                                                  axes::Lanes::set(rs.margin), axes::F{_mm_load_ps(lr.inv_abs_dir)},
                                                  axes::F{_mm_load_ps(lr.never)});
        const __m128 m = _mm_min_ps(ta.v, _mm_shuffle_ps(ta.v, ta.v, _MM_SHUFFLE(1, 0, 3, 2)));
        return _mm_cvtss_f32(_mm_min_ss(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1))));
#else
        using namespace scalar;
        const sf at[3] = {{p[0]}, {p[1]}, {p[2]}};
        const si from[3] = {{first[0]}, {first[1]}, {first[2]}};
        return exact_reach<Lanes>(leap_axes(lr), rs.volume.dim, rs.margin, at, from, si{w}).v;
#endif
    }
    using namespace scalar;
    const uint16_t *dt = lv.distance_template;
    const si d[3] = {{dt[c[0] - first[0]]}, {dt[c[1] - first[1]]}, {dt[c[2] - first[2]]}};
    return template_reach<Lanes>(d, rs.margin, sf{lr.inv_max_abs}).v;
}

// Flags = false: the default (the conventional octree, exact leaps, compositing) compiled as
// such, the skip bound a constant kNoBound; true: half-skewed, the template leap and
// projections (the bound read from the ray's accumulator) as flags, one copy for every other
// combination. They are per-ray choices, read once per octant test, as OctreeLanes reads them.
template <bool Flags>
struct OctreeRuns {
    const RenderSetup &rs;
    const Ray &ray;
    const RayAccum &acc;  // projections: the skip bound follows the ray's extreme
    const bool skewed, exact, composite;
    const LeapRay lr;
    uint32_t level;
    int64_t k;
    float pending_reach = -1.0f;  // >= 0: an empty octant found after the last run, not yet leapt
    int32_t skipped_interval = -1;  // pre-integration: the interval of the point before k, if skipped
    bool handed_over = false;  // a run was: the next ones are as long as the ray's opacity says (run.h)

    // (Without Flags, `half_skewed` and `exact_leaps` must be the default's false and true.)
    HSO_INLINE OctreeRuns(const RenderSetup &setup, const Ray &r, const RayAccum &a, bool half_skewed = false,
                          bool exact_leaps = true)
        : rs(setup), ray(r), acc(a), skewed(Flags && half_skewed), exact(!Flags || exact_leaps),
          composite(!Flags || setup.projection == Projection::Composite), lr(make_leap_ray(r, setup.step)),
          level(setup.top), k(r.first) {}

    HSO_INLINE float reach_of(const OctreeLevel &lv, const float p[3], const int32_t c[3], const int32_t first[3],
                              uint32_t at_level) const {
        if (!Flags || exact) return octant_reach<true>(rs, lr, lv, p, c, first, at_level);
        return octant_reach<false>(rs, lr, lv, p, c, first, at_level);
    }

    HSO_INLINE bool next(Run &run, WorkerCounters &counters) {
        if (pending_reach >= 0.0f) {
            leap(pending_reach, counters);
            pending_reach = -1.0f;
        }
        const int64_t run_points = handed_over ? later_run_points(acc.rgba[3]) : kRunPoints;
        const uint32_t top = rs.top;
        const int32_t *dim = rs.volume.dim;
        int64_t begin = -1;
        while (k < ray.end) {
            float p[3];
            lattice_position(ray, k, rs.step, p);
            const int32_t c[3] = {cell_of(p[0], dim[0]), cell_of(p[1], dim[1]), cell_of(p[2], dim[2])};
            float reach = -1.0f;  // >= 0 once an empty octant to leap over is found
            RangeNode empty_node{0, 0};
            const int32_t bound = Flags && !composite ? acc.bound : kNoBound;
            if (!Flags && rs.leaf_levels) {
                // HSO_RESUME_HIGHEST: the largest transparent octant holding the point, in one
                // read (leaf_levels.h), counted as one node visit; the level moves straight there.
                const uint32_t leaf = octant_linear(rs.conventional[1].n, uint32_t(c[0] >> 1), uint32_t(c[1] >> 1),
                                                    uint32_t(c[2] >> 1));
                const uint32_t v = rs.leaf_levels[leaf];
                const bool transparent = v >= kTransparent;
                ++counters.node_visits;
                // Pre-integration's interval is any transparent octant's holding the point (their
                // values nest inside one interval): the leaf's node, one more visit.
                if (transparent && rs.interval_of_bin) {
                    empty_node = rs.conventional[1].nodes[leaf];
                    ++counters.node_visits;
                }
                // Not transparent: the largest octant without a transparent leaf, whose points
                // all join the run.
                const uint32_t to = v & (kTransparent - 1);
                if (to < level) counters.shifts_down += level - to;
                else counters.shifts_up += to - level;
                level = to;
                if (transparent) {
                    const OctantFirst first(c, level);
                    reach = reach_of(rs.conventional[level], p, c, first.cell, level);
                }
            } else {
                for (;;) {
                    reach = -1.0f;
                    if (conventional_empty(rs, c, level, bound, counters, &empty_node)) {
                        if (rs.resume == HSO_RESUME_CLIMB)
                            while (level < top && conventional_empty(rs, c, level + 1, bound, counters)) {
                                ++level;
                                ++counters.shifts_up;
                            }
                        const OctantFirst first(c, level);
                        reach = reach_of(rs.conventional[level], p, c, first.cell, level);
                    }
                    uint32_t h_index[3];
                    int32_t h_first[3];
                    if (Flags && skewed && level >= 2 && skewed_octant(c, level, h_index, h_first)) {
                        // Cases 1-3: take the farther leap. H's reach needs no memory, so its node is
                        // read only when H could beat what C already offers.
                        const float h_reach = reach_of(rs.skewed[level], p, c, h_first, level);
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
            }
            if (reach >= 0.0f && rs.interval_of_bin) {
                const int32_t interval = rs.interval_of_bin[empty_node.lo];
                if (skipped_interval >= 0 && interval != skipped_interval) {  // sample this point
                    if (begin < 0) begin = k;
                    ++k;
                    skipped_interval = -1;
                    if (k - begin >= run_points) break;
                    continue;
                }
                skipped_interval = interval;
            }
            if (reach >= 0.0f) {
                if (begin >= 0) {  // the run ends here; leap once it has been sampled
                    pending_reach = reach;
                    return hand_over(run, begin);
                }
                leap(reach, counters);
                continue;
            }
            // A visible leaf (with HSO_RESUME_HIGHEST, an octant of visible leaves): every lattice
            // point it holds joins the run, without probing each. (Stopping short of its far face
            // is harmless: the next point is probed.) An octant above the leaves adds no more
            // than the run has room for.
            const OctantFirst first(c, level);
            const float exit = octant_reach<true>(rs, lr, rs.conventional[level], p, c, first.cell, level);
            skipped_interval = -1;
            if (begin < 0) begin = k;
            const int64_t stop_at = level > 1 && begin + run_points < ray.end ? begin + run_points : ray.end;
            k += leap_points(lr, exit, k, stop_at);
            if (rs.resume == HSO_RESUME_TOP) {
                counters.shifts_up += top - level;
                level = top;
            }
            if (k - begin >= run_points) break;
        }
        if (begin < 0) return false;
        return hand_over(run, begin);
    }

   private:
    HSO_INLINE bool hand_over(Run &run, int64_t begin) {
        run = Run{begin, k};
        handed_over = true;
        return true;
    }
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
