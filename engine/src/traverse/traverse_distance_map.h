// HSO_ACCEL_DISTANCE_MAP, the paper's comparison method A, as a source of runs (run.h): every
// cell stores (a lower bound of) the Euclidean distance from its centre to the centre of the
// nearest non-transparent cell; 0 marks a cell that must be sampled. A ray leaps by what that
// distance guarantees; points where it cannot leap join the run being built.
#pragma once

#include "base/counters.h"
#include "base/lanes_scalar.h"
#include "base/octree_index.h"
#include "base/run.h"
#include "octree/leap.h"
#include "setup/kernel_types.h"
#include "setup/render_setup.h"

namespace hso {

// Half the diagonal of a cell: the farthest a point that maps to a cell lies from its centre
// (positions are clamped into [0, dim - 1] first, see below).
constexpr float kHalfCellDiagonal = 0.8660254f;

// How far (index units, margin deducted) a ray may travel from p, which lies in cell c whose
// map value is d > 0, while every point it reaches maps to a transparent cell. Clamping
// positions into [0, dim - 1] never lengthens a path and does not change their cells, so it
// measures from the clamped position: every point within the reach of it maps to a cell whose
// centre is closer to c's than d, hence transparent. May be <= 0 (no leap). A lane body:
// DistanceMapLanes runs it on W rays, the scalar traversal on scalar::Lanes.
template <class L>
HSO_INLINE typename L::F ball_reach(const int32_t dim[3], float margin, const typename L::F p[3],
                                    const typename L::I c[3], typename L::I d) {
    using F = typename L::F;
    F off2 = L::set(0.0f);
    for (int a = 0; a < 3; ++a) {
        const F edge = L::set(float(dim[a] - 1));
        F q = select(p[a] < L::set(0.0f), L::set(0.0f), p[a]);
        q = select(q > edge, edge, q);
        const F o = q - (to_float(c[a]) + L::set(0.5f));
        off2 = off2 + o * o;
    }
    return to_float(d) - sqrt(off2) - L::set(kHalfCellDiagonal) - L::set(margin);
}

HSO_INLINE float ball_reach(const RenderSetup &rs, const float p[3], const int32_t c[3], uint8_t d) {
    using namespace scalar;
    const sf at[3] = {{p[0]}, {p[1]}, {p[2]}};
    const si cell[3] = {{c[0]}, {c[1]}, {c[2]}};
    return ball_reach<Lanes>(rs.volume.dim, rs.margin, at, cell, si{d}).v;
}

struct DistanceMapRuns {
    const RenderSetup &rs;
    const Ray &ray;
    const RayAccum &acc;  // its opacity sets the length of its later runs
    const LeapRay lr;
    int64_t k = 0;
    float pending_reach = -1.0f;  // > 0: a leap found after the last run, not yet taken
    bool handed_over = false;  // a run was: the next ones are as long as the ray's opacity says (run.h)

    HSO_INLINE DistanceMapRuns(const RenderSetup &setup, const Ray &r, const RayAccum &a)
        : rs(setup), ray(r), acc(a), lr(make_leap_ray(r, setup.step)) {}

    HSO_INLINE bool next(Run &run, WorkerCounters &counters) {
        if (pending_reach > 0.0f) {
            leap(pending_reach, counters);
            pending_reach = -1.0f;
        }
        const int64_t run_points = handed_over ? later_run_points(acc.rgba[3]) : kRunPoints;
        const int32_t *dim = rs.volume.dim;
        int64_t begin = -1;
        while (k < ray.count) {
            float p[3];
            lattice_position(ray, k, rs.step, p);
            const int32_t c[3] = {cell_of(p[0], dim[0]), cell_of(p[1], dim[1]), cell_of(p[2], dim[2])};
            ++counters.node_visits;
            const uint8_t d = rs.distance_map[c[0] + int64_t(dim[0]) * (c[1] + int64_t(dim[1]) * c[2])];
            const float reach = d != 0 ? ball_reach(rs, p, c, d) : 0.0f;
            if (reach > 0.0f) {
                if (begin >= 0) {  // the run ends here; leap once it has been sampled
                    pending_reach = reach;
                    return hand_over(run, begin);
                }
                leap(reach, counters);
                continue;
            }
            if (begin < 0) begin = k;
            ++k;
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
        const int64_t n = leap_points(lr, reach * lr.inv_length, k, ray.count);
        k += n;
        ++counters.leaps;
        counters.skipped += uint64_t(n);
    }
};

// DistanceMapRuns through trace_ray, one ray: the one copy (kernel/kernel_scalar.cpp) for the
// scalar tile loop (render.cpp) and the rays too long for DistanceMapLanes.
void trace_distance_map_scalar(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                               WorkerCounters &counters);

}  // namespace hso
