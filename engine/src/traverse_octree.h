// HSO_ACCEL_OCTREE and HSO_ACCEL_HALF_SKEWED: the paper's ray traversal (its Table 1, Fig. 3).
//
// At a lattice point, at the current level, test the conventional octant C and (with Skewed)
// the half-skewed octant H that hold the point:
//   case 1  C empty,     H not empty   leap to C's boundary
//   case 2  C not empty, H empty       leap to H's boundary
//   case 3  C empty,     H empty       leap by the farther of the two
//   case 4  neither empty              descend one level (at the leaf level: sample)
// The leap length comes from the distance template (Exact = false) or from the ray's exit
// distance out of the octant box (Exact = true). After a leap the ray resumes at the level the
// render desc's hso_resume names.
#pragma once

#include <cmath>

#include "integrate.h"
#include "leap.h"
#include "octree_index.h"

namespace hso {

// The result of testing the octants that hold one cell at one level.
struct Probe {
    bool c_empty, h_empty;
    int32_t c_first[3], h_first[3];   // first cell of each octant, per axis
};

template <bool Skewed>
HSO_INLINE Probe probe(const RenderSetup &rs, const int32_t c[3], uint32_t level,
                   WorkerCounters &counters) {
    Probe pr;
    const OctreeLevel &cl = rs.conventional[level];
    ++counters.node_visits;
    pr.c_empty = range_transparent(
        rs.bin_prefix,
        cl.nodes[octant_linear(cl.n, uint32_t(c[0] >> level), uint32_t(c[1] >> level),
                               uint32_t(c[2] >> level))]);
    for (int a = 0; a < 3; ++a) pr.c_first[a] = (c[a] >> level) << level;
    pr.h_empty = false;
    if (Skewed && level >= 2) {
        const int32_t i = skewed_index(c[0], level), j = skewed_index(c[1], level),
                      k = skewed_index(c[2], level);
        if ((i | j | k) >= 0) {  // cells in the first half-octant of an axis have no H octant
            const OctreeLevel &hl = rs.skewed[level];
            ++counters.node_visits;
            pr.h_empty = range_transparent(
                rs.bin_prefix, hl.nodes[octant_linear(hl.n, uint32_t(i), uint32_t(j), uint32_t(k))]);
            pr.h_first[0] = skewed_first_cell(i, level);
            pr.h_first[1] = skewed_first_cell(j, level);
            pr.h_first[2] = skewed_first_cell(k, level);
        }
    }
    return pr;
}

// How far (reference voxels, margin deducted) the ray may travel from p, which lies in cell c,
// before it could leave the octant whose cells start at `first` at this level.
template <bool Exact>
HSO_INLINE float octant_reach(const RenderSetup &rs, const LeapRay &lr, const OctreeLevel &lv,
                          const float p[3], const int32_t c[3], const int32_t first[3],
                          uint32_t level) {
    if (Exact) {
        // The ray's exit from the octant box. A face on the volume's side is no boundary: every
        // position beyond it still maps to this octant's cells (cell_of clamps).
        const int32_t w = int32_t(octant_width(level));
        float t = INFINITY;
        for (int a = 0; a < 3; ++a) {
            if (lr.zero[a]) continue;
            float gap;
            if (lr.positive[a]) {
                const int32_t end = first[a] + w;
                gap = end >= rs.volume.dim[a] ? INFINITY : float(end) - p[a];
            } else {
                gap = first[a] <= 0 ? INFINITY : p[a] - float(first[a]);
            }
            gap -= rs.margin;
            const float ta = (gap > 0.0f ? gap : 0.0f) * lr.inv_abs_dir[a];
            t = ta < t ? ta : t;
        }
        return t;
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

template <class T, bool Shade, bool Skewed, bool Exact>
void trace_octree(const RenderSetup &rs, const Ray &ray, RayAccum &acc, WorkerCounters &counters) {
    const LeapRay lr = make_leap_ray(ray, rs.step);
    const uint32_t top = rs.top;
    const int32_t *dim = rs.volume.dim;
    uint32_t level = top;
    int64_t k = 0;
    while (k < ray.count) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        const int32_t c[3] = {cell_of(p[0], dim[0]), cell_of(p[1], dim[1]), cell_of(p[2], dim[2])};
        for (;;) {
            Probe pr = probe<Skewed>(rs, c, level, counters);
            if (!pr.c_empty && !pr.h_empty) {          // case 4
                if (level > 1) {
                    --level;
                    ++counters.shifts_down;
                    continue;
                }
                // A visible leaf: sample every lattice point it holds, without probing each.
                // (Stopping short of its far face is harmless: the next point is probed.)
                const int32_t first[3] = {pr.c_first[0], pr.c_first[1], pr.c_first[2]};
                const float reach = octant_reach<true>(rs, lr, rs.conventional[1], p, c, first, 1);
                const int64_t end = k + leap_points(lr, reach, k, ray.count);
                if (integrate_sample<T, Shade>(rs, ray, p, acc, counters)) {
                    ++counters.terminated;
                    counters.lattice_points += uint64_t(k + 1);
                    return;
                }
                for (++k; k < end; ++k) {
                    lattice_position(ray, k, rs.step, p);
                    if (integrate_sample<T, Shade>(rs, ray, p, acc, counters)) {
                        ++counters.terminated;
                        counters.lattice_points += uint64_t(k + 1);
                        return;
                    }
                }
                if (rs.resume == HSO_RESUME_TOP) {
                    counters.shifts_up += top - level;
                    level = top;
                }
                break;
            }
            if (rs.resume == HSO_RESUME_CLIMB) {
                while (level < top) {
                    const Probe up = probe<Skewed>(rs, c, level + 1, counters);
                    if (!up.c_empty && !up.h_empty) break;
                    pr = up;
                    ++level;
                    ++counters.shifts_up;
                }
            }
            float reach = 0.0f;                        // cases 1 to 3
            if (pr.c_empty)
                reach = octant_reach<Exact>(rs, lr, rs.conventional[level], p, c, pr.c_first, level);
            if (Skewed && pr.h_empty) {
                const float h = octant_reach<Exact>(rs, lr, rs.skewed[level], p, c, pr.h_first, level);
                reach = h > reach ? h : reach;
            }
            const int64_t n = leap_points(lr, reach, k, ray.count);
            k += n;
            ++counters.leaps;
            counters.skipped += uint64_t(n);
            if (rs.resume == HSO_RESUME_TOP) {
                counters.shifts_up += top - level;
                level = top;
            } else if (rs.resume == HSO_RESUME_UP_ONE && level < top) {
                ++level;
                ++counters.shifts_up;
            }
            break;
        }
    }
    counters.lattice_points += uint64_t(ray.count);
}

}  // namespace hso
