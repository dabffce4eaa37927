// The one private layout function: where every part of the engine lives inside the caller's
// block. hso_engine_memory_requirements() reports its total and hso_engine_create() carves the
// block by it, so the two can never disagree (the miniaudio "heap layout" pattern).
//
// The caller's block, in order (every region starts on a 64-byte boundary):
//
//   +------------------------------+  0
//   | Engine                       |  config, layout, job system, kernel, busy flag, timings
//   +------------------------------+  conventional[1].offset
//   | C: level 1 | 2 | ... | top   |  2-byte (lo, hi) nodes, dense, x fastest, levels packed
//   +------------------------------+  skewed[2].offset
//   | H: level 2 | ... | top       |  the half-skewed overlay (about 1/8 of C)
//   +------------------------------+  templates[1]
//   | templates, one per level     |  uint16 chamfer distances, padded to 16 entries
//   +------------------------------+  tf_source
//   | transfer function            |  source table, baked rows (8 floats each), entry and bin
//   |                              |  prefix counts, the 64 Kbit (lo, hi) transparency table,
//   |                              |  a byte per leaf (its largest transparent octant's level);
//   |                              |  with preintegration the segment table and its own bits
//   |                              |  and leaf bytes
//   +------------------------------+  dm_map (only with build_distance_map)
//   | distance map | 16-bit scratch|  one byte per cell; squared distances between passes;
//   |                              |  with preintegration a second map, for its classification
//   +------------------------------+  ray_bounds
//   | ray bounds                   |  a render's nearest and farthest depth per pixel block
//   +------------------------------+  workers
//   | WorkerScratch x workers      |  counters, distance-transform lines, octree-build rows
//   +------------------------------+  total
//
// The voxels are never in the block: they stay in the caller's array, read in place. The SIMD
// traversal reads each node with a 4-byte gather, two bytes past the node; every node region is
// followed by another region of the block, so that read never leaves it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/config.h"

namespace hso {

constexpr size_t kArenaAlignment = 64;

// One dense level of min/max octants, x fastest.
struct LevelGrid {
    uint32_t n[3];
    uint64_t count;   // n[0] * n[1] * n[2]
    size_t offset;    // of its first RangeNode
};

struct Layout {
    uint32_t levels;                                  // C has levels 1 .. levels
    LevelGrid conventional[HSO_MAX_OCTREE_LEVELS + 1];  // [0] unused
    LevelGrid skewed[HSO_MAX_OCTREE_LEVELS + 1];        // [0], [1] unused (H has no leaf level)
    uint64_t conventional_nodes, skewed_nodes;

    size_t templates[HSO_MAX_OCTREE_LEVELS + 1];      // uint16 chamfer table per level
    size_t template_stride[HSO_MAX_OCTREE_LEVELS + 1]; // entries, padded for vector loads

    size_t tf_source;        // float[4 * HSO_MAX_TRANSFER_FUNCTION_ENTRIES]: the caller's table
    size_t tf_baked;         // float[8 * ...]: rows of colour + step-corrected opacity and their
                             // differences to the next row, per render step (classify.h)
    size_t tf_entry_prefix;  // uint32[entries + 1]: count of entries with opacity > 0 below i
    size_t tf_bin_prefix;    // uint32[257]: count of non-transparent 8-bit bins below q
    size_t tf_range_bits;    // uint64[1024]: bit (hi << 8 | lo) set when [lo, hi] is transparent
    size_t tf_leaf_levels;   // uint8 per octant of C, level 1 first: the level of the largest
                             // transparent octant of C holding it, or of the largest without a
                             // transparent leaf (leaf_levels.h)
    // Pre-integration (segment_table.h), only with cfg.preintegration (else all 0):
    size_t seg_rows;         // float[4 * kSegmentNodes^2]: segment (front i, back j) at i * n + j
    size_t seg_node_prefix;  // uint32[kSegmentNodes + 1]: visible nodes below m (segment_table.cpp)
    size_t seg_range_bits;   // uint64[1024]: as tf_range_bits, over the segment grid's nodes
    size_t seg_interval;     // int32[256]: the transparent interval each such bin lies in
    size_t seg_dm_bits;      // uint64[1024]: only the interval the distance map may skip
    size_t seg_leaf_levels;  // as tf_leaf_levels, for transparency under seg_range_bits

    uint64_t cells;          // dims[0] * dims[1] * dims[2]
    size_t dm_map;           // uint8[cells] safe distances, or 0 without a distance map
    size_t dm_seg_map;       // the same for pre-integration's classification (0 without it)
    size_t dm_scratch;       // uint16[cells] squared distances between transform passes

    size_t ray_bounds;       // float[2 * kBoundBlocks^2] per worker: a render's ray bounds (ray_bounds.h)
    size_t workers;          // first WorkerScratch
    size_t worker_stride;    // bytes per worker
    size_t edt_line;         // entries per distance-transform line buffer (0: no distance map)
    size_t build_line;       // offset, inside a worker's scratch, of two int32[dims[0]] rows
                             // the leaf builder fills with column minima and maxima
    size_t tile_rays;        // offset, inside a worker's scratch, of Ray[kTileRays] (a tile's rays)

    size_t total;
    // Byte counts reported in hso_memory_requirements.
    size_t conventional_bytes, skewed_bytes, template_bytes, tf_bytes, dm_bytes, scratch_bytes;
};

}  // namespace hso
