// Where the rays of each block of pixels may first and last meet visible space, so the octree
// traversals start at the first lattice point that could be visible and stop after the last
// (Ray::first, Ray::end), instead of descending through the empty space in front of the data
// and behind it on every ray.
//
// Per render, the visible octants of one coarse C level (not transparent under the render's
// classification) are widened by a cell and projected onto the image; each block of pixels keeps
// the nearest and farthest depth of the octants whose footprint covers it. A ray misses every
// octant whose footprint does not hold its pixel, and meets the others no nearer than their
// nearest depth, so the points it leaves out before first (after end) are farther than a cell
// from any visible octant: in transparent space, where every sample has opacity exactly 0. The
// image is the one without bounds, bit for bit; counters count the points left out as skipped.
//
// Pre-integration too: it composites the segment between two skipped points whose transparent
// octants lie in different transparent intervals of values (the path between them crossed a
// visible octant without a lattice point in it; traverse_octree.h). The points before first
// lie on a path that meets no visible octant, so they share one interval, and so do the points
// from end on. The bounds keep a point of each: first is rounded down, so the traversal starts
// on a point at or before the nearest depth (in the prefix's interval, as the unbounded
// traversal's skipped point there), and end - 1 lies past the farthest depth, so the tail's first
// point is tested (preintegration_test, "a long step over a thin shell ...").
//
// Depths are measured in index space from the eye: the distance to it (perspective) or along the
// view axis (orthographic). Along a ray the depth at t is at most depth(entry) + |dir| t (the
// triangle inequality) and at least (entry - eye) . dir / |dir| + |dir| t, which is what the
// near and far bounds need; the slack covers the rounding of the double arithmetic.
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "base/ray.h"

namespace hso {

constexpr uint32_t kBoundBlocks = 128;                    // blocks per image side, at most
constexpr uint64_t kBoundOctants = uint64_t(1) << 15;     // the coarse level's octants, at most

struct RayBounds {
    bool active;              // false: every ray keeps first = 0, end = count
    bool orthographic;
    uint32_t level;           // the C level whose octants were projected
    uint32_t block;           // pixels per block side
    uint32_t columns, rows;   // blocks per row and column
    double eye[3];            // in the engine's (local) index space
    double axis[3];           // orthographic: the unit view direction in index space
    double base;              // depths are stored relative to this (precision for a far eye)
    float *near_depth;        // per block: nearest depth of a visible octant over it; +inf: none
    float *far_depth;         // per block: farthest such depth; -inf: none
};

// What rounding the double arithmetic of the bounds can cost a depth, at most (index units): far
// below a cell, which is the margin the widened octants already keep.
constexpr double kBoundSlack = 0.25;

// Bytes of the two per-block tables of one worker (plan_layout() reserves one pair per worker:
// the workers project the octants into their own tables, merged into worker 0's).
constexpr uint64_t kBoundTableBytes = 2 * uint64_t(kBoundBlocks) * kBoundBlocks * sizeof(float);

// The bounds of the rays of pixels (x0 + i, y), i = 0 .. n - 1 (n <= DL::W), in DL's double lanes,
// inside make_rays (setup/camera.h) so a ray's bounds are the same at every SIMD level, bit for
// bit. `entry` and `dir` are the Ray's float fields, `points` its count (as a double; a miss's
// lane is left out when the ray is stored); *first and *end come in as 0 and points and are
// narrowed: first .. end - 1 are the points that may be visible.
template <class DL>
HSO_INLINE void bound_rays(const RayBounds &b, uint32_t x0, uint32_t n, uint32_t y, double step,
                           const typename DL::D entry[3], const typename DL::D dir[3], typename DL::D points,
                           typename DL::D *first, typename DL::D *end) {
    using D = typename DL::D;
    using M = typename DL::M;
    constexpr int W = DL::W;
    alignas(64) double near[W], far[W];
    const uint32_t row = (y / b.block) * b.columns;
    for (int i = 0; i < W; ++i) {
        const uint32_t c = row + (x0 + (uint32_t(i) < n ? uint32_t(i) : 0)) / b.block;  // lanes past n: unused
        near[i] = double(b.near_depth[c]);
        far[i] = double(b.far_depth[c]);
    }
    const D zero = DL::set(0.0);
    const D nearest = DL::load(near) + DL::set(b.base), farthest = DL::load(far) + DL::set(b.base);
    const M covered = nearest <= farthest;  // else no visible octant covers the block: no points
    // The ray's depth at t lies in [low + rate t, high + rate t].
    D v[3];
    for (int a = 0; a < 3; ++a) v[a] = entry[a] - DL::set(b.eye[a]);
    D high, low, rate;
    if (b.orthographic) {
        high = low = v[0] * DL::set(b.axis[0]) + v[1] * DL::set(b.axis[1]) + v[2] * DL::set(b.axis[2]);
        rate = dir[0] * DL::set(b.axis[0]) + dir[1] * DL::set(b.axis[1]) + dir[2] * DL::set(b.axis[2]);
    } else {
        rate = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        high = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        low = (v[0] * dir[0] + v[1] * dir[1] + v[2] * dir[2]) / rate;
    }
    // A ray the depths cannot bound keeps all its points (abs(x) <= max: finite, not NaN).
    const D largest = DL::set(__DBL_MAX__);
    const M usable = covered & (rate > zero) & (abs(high) <= largest) & (abs(low) <= largest);
    // Lattice points per unit of depth (the rounding of this product and of the divisions above
    // is far inside the slack).
    const D per_depth = DL::set(1.0) / (rate * DL::set(step));
    const D slack = DL::set(kBoundSlack) + DL::set(1e-9) * abs(high);
    // Points k < lo: depth < nearest; points k >= hi: depth > farthest.
    D lo = floor((nearest - slack - high) * per_depth);
    D hi = floor((farthest + slack - low) * per_depth) + DL::set(2.0);
    lo = select(lo > zero, select(lo < points, lo, points), zero);  // NaN: 0
    hi = select(hi < points, select(lo < hi, hi, lo), points);
    *first = select(usable, lo, select(covered, *first, points));
    *end = select(usable, hi, select(covered, *end, points));
}

}  // namespace hso
