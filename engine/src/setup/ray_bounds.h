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

// Narrows ray->first and ray->end for the ray of pixel (x, y) (count > 0), `step` the render's.
void bound_ray(const RayBounds &b, uint32_t x, uint32_t y, float step, Ray *ray);

}  // namespace hso
