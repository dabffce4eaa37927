// The octrees as 32-bit SIMD lanes index them (traverse_octree_lanes.h): per-level node counts,
// and byte offsets from one base, so a lane's node is one gather away. Built once per render.
#pragma once

#include <cstdint>

#include "octree/octree.h"

namespace hso {

// Rays longer than this (lattice points) leave the lanes for the scalar traversal: lane indices
// and per-ray counters are 32-bit.
constexpr int64_t kMaxLaneRay = int64_t(1) << 24;

// Per-level tables of the octrees as 32-bit lanes can index them: node counts per axis and byte
// offsets of each level from the first node of C (H lies after C in the arena), plus the
// distance templates' offsets from the first template. Index = level - 1.
struct LaneOctree {
    const unsigned char *nodes = nullptr;      // C level 1's first node
    const unsigned char *templates = nullptr;  // level 1's template
    alignas(64) int32_t c_n0[16], c_n1[16], c_offset[16];
    alignas(64) int32_t h_n0[16], h_n1[16], h_offset[16];
    alignas(64) int32_t template_offset[16];
    bool usable = false;  // false: a node lies beyond a 31-bit offset or the octree has more
                          // than 16 levels (the scalar traversal then takes every ray)
};


}  // namespace hso
