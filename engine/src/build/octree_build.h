// Building the acceleration structures that depend only on the voxels (done once, at engine
// creation, on all workers): the value range and quantizer, the conventional min/max octree C,
// the half-skewed overlay H, the distance templates and the tables that index them from 32-bit
// lanes.
#pragma once

#include "arena/engine.h"

namespace hso {

// Scans the voxels for their range and sets e->value_min/max and e->quantizer.
void scan_value_range(Engine *e);
// Builds C, level 1 (2-cell leaves) from the voxels, each higher level from the one below.
void build_conventional_octree(Engine *e);
// Builds H, levels 2 .. top, from C's levels 1 .. top - 1 (the paper's eq. 2).
void build_half_skewed_octree(Engine *e);
// Fills the per-level distance templates.
void build_distance_templates(Engine *e);
// Fills e->lane_octree, the levels' tables for the SIMD traversals (octree_lanes.h).
void describe_lane_octree(Engine *e);

// The template's generator: chamfer distance (10 per axis step) from cell j of an octant w
// cells wide to the octant's boundary cells, along one axis. The 3-D template value of a cell is
// the minimum over its three axes, because the nearest boundary of a box is always reached
// straight along one axis (a 14 or 17 step never beats it). distance_template_test checks this
// against a full 10/14/17 chamfer transform.
inline uint16_t template_distance(uint32_t w, uint32_t j) {
    const uint32_t to_low = j, to_high = w - 1 - j;
    return uint16_t(10u * (to_low < to_high ? to_low : to_high));
}

}  // namespace hso
