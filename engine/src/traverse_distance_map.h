// HSO_ACCEL_DISTANCE_MAP, the paper's comparison method A: every cell stores (a lower bound of)
// the Euclidean distance from its centre to the centre of the nearest non-transparent cell; 0
// marks a cell that must be sampled. A ray leaps by what that distance guarantees.
#pragma once

#include <cmath>

#include "integrate.h"
#include "leap.h"
#include "octree_index.h"

namespace hso {

// Half the diagonal of a cell: the farthest a point that maps to a cell lies from its centre
// (positions are clamped into [0, dim - 1] first, see below).
constexpr float kHalfCellDiagonal = 0.8660254f;

// How far (index units, margin deducted) a ray may travel from p, which lies in cell c whose
// map value is d > 0, while every point it reaches maps to a transparent cell. Clamping
// positions into [0, dim - 1] never lengthens a path and does not change their cells, so it
// measures from the clamped position: every point within the reach of it maps to a cell whose
// centre is closer to c's than d, hence transparent. May be <= 0 (no leap).
HSO_INLINE float ball_reach(const RenderSetup &rs, const float p[3], const int32_t c[3], uint8_t d) {
    float off2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
        float q = p[a] < 0.0f ? 0.0f : p[a];
        q = q > float(rs.volume.dim[a] - 1) ? float(rs.volume.dim[a] - 1) : q;
        const float o = q - (float(c[a]) + 0.5f);
        off2 += o * o;
    }
    return float(d) - std::sqrt(off2) - kHalfCellDiagonal - rs.margin;
}

template <class T, bool Shade>
void trace_distance_map(const RenderSetup &rs, const Ray &ray, RayAccum &acc,
                        WorkerCounters &totals) {
    RayCounters counters(totals);
    const LeapRay lr = make_leap_ray(ray, rs.step);
    const int32_t *dim = rs.volume.dim;
    int64_t k = 0;
    while (k < ray.count) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        const int32_t c[3] = {cell_of(p[0], dim[0]), cell_of(p[1], dim[1]), cell_of(p[2], dim[2])};
        ++counters.node_visits;
        const uint8_t d = rs.distance_map[c[0] + int64_t(dim[0]) * (c[1] + int64_t(dim[1]) * c[2])];
        if (d != 0) {
            const float reach = ball_reach(rs, p, c, d);
            if (reach > 0.0f) {
                const int64_t n = leap_points(lr, reach * lr.inv_length, k, ray.count);
                k += n;
                ++counters.leaps;
                counters.skipped += uint64_t(n);
                continue;
            }
        }
        if (integrate_sample<T, Shade>(rs, ray, p, acc, counters)) {
            ++counters.terminated;
            counters.lattice_points += uint64_t(k + 1);
            return;
        }
        ++k;
    }
    counters.lattice_points += uint64_t(ray.count);
}

}  // namespace hso
