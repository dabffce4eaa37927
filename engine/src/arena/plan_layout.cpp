// plan_layout(): the arena map. Every byte the engine touches is placed here.
#include "arena/plan_layout.h"

#include "arena/engine.h"
#include "base/octree_index.h"
#include "classify/classify_segment.h"
#include "setup/ray_bounds.h"

namespace hso {
namespace {

// Appends regions to the arena plan, 64-byte aligned, noting any size_t overflow.
struct Planner {
    size_t end = 0;
    bool overflow = false;

    static bool mul(size_t a, size_t b, size_t *r) { return __builtin_mul_overflow(a, b, r); }

    size_t take(size_t bytes) {
        size_t aligned;
        if (__builtin_add_overflow(end, kArenaAlignment - 1, &aligned)) overflow = true;
        aligned &= ~(kArenaAlignment - 1);
        size_t next;
        if (__builtin_add_overflow(aligned, bytes, &next)) overflow = true;
        if (overflow) return 0;
        end = next;
        return aligned;
    }
    size_t take(size_t count, size_t size) {
        size_t bytes;
        if (mul(count, size, &bytes)) {
            overflow = true;
            return 0;
        }
        return take(bytes);
    }
};

LevelGrid grid(uint32_t n0, uint32_t n1, uint32_t n2) {
    LevelGrid g{};
    g.n[0] = n0;
    g.n[1] = n1;
    g.n[2] = n2;
    g.count = uint64_t(n0) * n1 * n2;
    return g;
}

}  // namespace

hso_status plan_layout(const EngineConfig &cfg, Layout *out) {
    Layout l{};
    Planner p;
    const uint32_t *d = cfg.volume.dims;
    p.take(sizeof(Engine));

    // Each octree's levels are packed back to back in one region (nodes are byte-aligned), so
    // their bytes are exactly 2 per node.
    l.levels = cfg.levels;
    for (uint32_t lv = 1; lv <= l.levels; ++lv) {
        l.conventional[lv] = grid(conventional_count(d[0], lv), conventional_count(d[1], lv),
                                  conventional_count(d[2], lv));
        l.conventional[lv].offset = size_t(l.conventional_nodes) * sizeof(RangeNode);
        l.conventional_nodes += l.conventional[lv].count;
    }
    for (uint32_t lv = 2; lv <= l.levels; ++lv) {
        l.skewed[lv] = grid(skewed_count(d[0], lv), skewed_count(d[1], lv), skewed_count(d[2], lv));
        l.skewed[lv].offset = size_t(l.skewed_nodes) * sizeof(RangeNode);
        l.skewed_nodes += l.skewed[lv].count;
    }
    const size_t c_base = p.take(size_t(l.conventional_nodes), sizeof(RangeNode));
    const size_t h_base = p.take(size_t(l.skewed_nodes), sizeof(RangeNode));
    for (uint32_t lv = 1; lv <= l.levels; ++lv) l.conventional[lv].offset += c_base;
    for (uint32_t lv = 2; lv <= l.levels; ++lv) l.skewed[lv].offset += h_base;
    l.conventional_bytes = size_t(l.conventional_nodes) * sizeof(RangeNode);
    l.skewed_bytes = size_t(l.skewed_nodes) * sizeof(RangeNode);

    size_t mark = p.end;
    for (uint32_t lv = 1; lv <= l.levels; ++lv) {
        // Padded to a whole number of 32-byte vectors of uint16.
        l.template_stride[lv] = (octant_width(lv) + 15) & ~size_t(15);
        l.templates[lv] = p.take(l.template_stride[lv], sizeof(uint16_t));
    }
    l.template_bytes = p.end - mark;

    mark = p.end;
    l.tf_source = p.take(4 * size_t(HSO_MAX_TRANSFER_FUNCTION_ENTRIES), sizeof(float));
    l.tf_baked = p.take(kTableRowFloats * size_t(HSO_MAX_TRANSFER_FUNCTION_ENTRIES), sizeof(float));
    l.tf_entry_prefix = p.take(HSO_MAX_TRANSFER_FUNCTION_ENTRIES + 1, sizeof(uint32_t));
    l.tf_bin_prefix = p.take(257, sizeof(uint32_t));
    l.tf_range_bits = p.take(65536 / 64, sizeof(uint64_t));
    // A byte per octant of C (leaf_levels.h), 4 for the SIMD traversal's 4-byte gather, and
    // whole 64-byte lines (so the regions' byte counts hold no padding).
    const size_t leaf_level_bytes = (size_t(l.conventional_nodes) + 4 + kArenaAlignment - 1) & ~(kArenaAlignment - 1);
    l.tf_leaf_levels = p.take(leaf_level_bytes, 1);
    if (cfg.preintegration) {
        l.seg_rows = p.take(kSegmentEntryFloats * size_t(kSegmentNodes) * kSegmentNodes, sizeof(float));
        l.seg_node_prefix = p.take(kSegmentNodes + 1, sizeof(uint32_t));
        l.seg_range_bits = p.take(65536 / 64, sizeof(uint64_t));
        l.seg_interval = p.take(256, sizeof(int32_t));
        l.seg_dm_bits = p.take(65536 / 64, sizeof(uint64_t));
        l.seg_leaf_levels = p.take(leaf_level_bytes, 1);
    }
    l.tf_bytes = p.end - mark;

    l.cells = uint64_t(d[0]) * d[1] * d[2];
    mark = p.end;
    if (cfg.distance_map) {
        l.dm_map = p.take(size_t(l.cells), sizeof(uint8_t));
        // Pre-integration skips other cells (segment_table.h): its own map, built beside the
        // plain one at each transfer-function change, so no render rebuilds a map.
        if (cfg.preintegration) l.dm_seg_map = p.take(size_t(l.cells), sizeof(uint8_t));
        l.dm_scratch = p.take(size_t(l.cells), sizeof(uint16_t));
    }
    l.dm_bytes = p.end - mark;

    // The ray bounds, one table per worker (counted with the scratch: a render's working memory),
    // then worker scratch: counters, then (with a distance map) the line buffers of the
    // Felzenszwalb-Huttenlocher transform, each long enough for the longest axis plus one, then
    // the leaf builder's two rows, then the rays of the tile the worker renders.
    mark = p.end;
    l.ray_bounds = p.take(cfg.workers, size_t(kBoundTableBytes));
    uint32_t longest = d[0] > d[1] ? d[0] : d[1];
    longest = longest > d[2] ? longest : d[2];
    l.edt_line = cfg.distance_map ? size_t(longest) + 1 : 0;
    l.build_line = sizeof(WorkerScratch) + l.edt_line * kEdtBytesPerEntry;
    l.tile_rays = (l.build_line + 2 * size_t(d[0]) * sizeof(int32_t) + alignof(Ray) - 1) & ~(alignof(Ray) - 1);
    l.worker_stride = (l.tile_rays + kTileRays * sizeof(Ray) + kArenaAlignment - 1) & ~(kArenaAlignment - 1);
    l.workers = p.take(cfg.workers, l.worker_stride);
    l.scratch_bytes = p.end - mark + sizeof(JobSystem);

    l.total = p.take(0);
    if (p.overflow) return HSO_ERROR_SIZE_OVERFLOW;
    *out = l;
    return HSO_OK;
}

}  // namespace hso
