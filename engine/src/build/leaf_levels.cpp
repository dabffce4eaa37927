#include "build/leaf_levels.h"

#include <cstring>

#include "arena/job_system.h"
#include "octree/octree.h"

namespace hso {
namespace {

// One level's bytes from its parent level's, a slice of octants (z = k) per job item.
struct LevelJob {
    const Engine *e;
    TransparencyBits transparent;
    uint32_t level;
    uint8_t *out;             // this level's bytes
    const uint8_t *parent;    // the level above's (unused at the top)
};

void build_slice(void *raw, uint32_t k, uint32_t) {
    const LevelJob &job = *static_cast<const LevelJob *>(raw);
    const Layout &l = job.e->layout;
    const LevelGrid &g = l.conventional[job.level];
    const RangeNode *nodes = job.e->at<const RangeNode>(g.offset);
    const uint8_t own = uint8_t(kTransparent | job.level);
    // A leaf that is not transparent is, alone, an octant without a transparent leaf (level 1);
    // above the leaves 0 until the visible pass.
    const uint8_t clear = job.level == 1 ? 1 : 0;
    for (uint32_t j = 0; j < g.n[1]; ++j) {
        const size_t row = size_t(octant_linear(g.n, 0, j, k));
        const RangeNode *node = nodes + row;
        uint8_t *out = job.out + row;
        if (job.level == l.levels) {
            for (uint32_t i = 0; i < g.n[0]; ++i) out[i] = job.transparent.empty(node[i]) ? own : clear;
            continue;
        }
        // Two octants per parent along x: the parent's byte where it is transparent, else each
        // one's own test.
        const uint8_t *in = job.parent + octant_linear(l.conventional[job.level + 1].n, 0, j >> 1, k >> 1);
        for (uint32_t i = 0; i < g.n[0]; i += 2) {
            const uint8_t v = in[i >> 1];
            const bool pair = i + 1 < g.n[0];
            if (v >= kTransparent) {
                out[i] = v;
                if (pair) out[i + 1] = v;
                continue;
            }
            out[i] = job.transparent.empty(node[i]) ? own : clear;
            if (pair) out[i + 1] = job.transparent.empty(node[i + 1]) ? own : clear;
        }
    }
}

// Octants without a transparent leaf, bottom up from level 2 (the leaves are the transparent
// pass's): a slice (z = k) of one level's octants that are not transparent (byte 0) gets its
// level where every child it has is such an octant.
struct VisibleJob {
    const Layout *l;
    uint32_t level;
    uint8_t *out;             // this level's bytes
    const uint8_t *child;     // the level below's
};

// 1 .. kTransparent - 1: an octant without a transparent leaf.
HSO_INLINE bool all_visible(uint8_t byte) { return uint8_t(byte - 1) < kTransparent - 1; }

void mark_visible_slice(void *raw, uint32_t k, uint32_t) {
    const VisibleJob &job = *static_cast<const VisibleJob *>(raw);
    const LevelGrid &g = job.l->conventional[job.level], &c = job.l->conventional[job.level - 1];
    const uint8_t own = uint8_t(job.level);
    // A child outside the grid is its neighbour inside again (the test is an AND).
    const uint32_t z0 = 2 * k, z1 = z0 + 1 < c.n[2] ? z0 + 1 : z0, n0 = g.n[0], cn0 = c.n[0];
    for (uint32_t j = 0; j < g.n[1]; ++j) {
        uint8_t *out = job.out + octant_linear(g.n, 0, j, k);
        const uint32_t y0 = 2 * j, y1 = y0 + 1 < c.n[1] ? y0 + 1 : y0;
        const uint8_t *row[4] = {job.child + octant_linear(c.n, 0, y0, z0), job.child + octant_linear(c.n, 0, y1, z0),
                                 job.child + octant_linear(c.n, 0, y0, z1), job.child + octant_linear(c.n, 0, y1, z1)};
        for (uint32_t i = 0; i < n0; ++i) {
            if (out[i] != 0) continue;  // transparent
            const uint32_t x0 = 2 * i, x1 = x0 + 1 < cn0 ? x0 + 1 : x0;
            bool all = true;
            for (const uint8_t *r : row) all = all && all_visible(r[x0]) && all_visible(r[x1]);
            if (all) out[i] = own;
        }
    }
}

// Top down: an octant inside one without a transparent leaf takes its byte (the largest's). A
// slice (z = k) of the level above, each such octant writing its children (a child outside the
// grid is its neighbour inside again, written twice): most octants are not such, so the
// children's level is mostly left alone.
struct InheritJob {
    const Layout *l;
    uint32_t level;           // the children's
    uint8_t *out;             // the children's bytes
    const uint8_t *parent;
};

void inherit_visible_slice(void *raw, uint32_t k, uint32_t) {
    const InheritJob &job = *static_cast<const InheritJob *>(raw);
    const LevelGrid &g = job.l->conventional[job.level + 1], &c = job.l->conventional[job.level];
    const uint32_t z0 = 2 * k, z1 = z0 + 1 < c.n[2] ? z0 + 1 : z0, n0 = g.n[0], cn0 = c.n[0];
    for (uint32_t j = 0; j < g.n[1]; ++j) {
        const uint8_t *in = job.parent + octant_linear(g.n, 0, j, k);
        const uint32_t y0 = 2 * j, y1 = y0 + 1 < c.n[1] ? y0 + 1 : y0;
        uint8_t *row[4] = {job.out + octant_linear(c.n, 0, y0, z0), job.out + octant_linear(c.n, 0, y1, z0),
                           job.out + octant_linear(c.n, 0, y0, z1), job.out + octant_linear(c.n, 0, y1, z1)};
        for (uint32_t i = 0; i < n0; ++i) {
            const uint8_t v = in[i];
            if (!all_visible(v)) continue;
            const uint32_t x0 = 2 * i, x1 = x0 + 1 < cn0 ? x0 + 1 : x0;
            for (uint8_t *r : row) r[x0] = r[x1] = v;
        }
    }
}

// A level's slices on the workers, or on this thread where the level is small: waking the
// workers costs more than a few thousand octants (each level's pass waits for the last).
void run_slices(Engine *e, JobFunction slice, void *job, const LevelGrid &g) {
    constexpr uint64_t kSerialOctants = uint64_t(1) << 15;
    if (g.count < kSerialOctants) {
        for (uint32_t k = 0; k < g.n[2]; ++k) slice(job, k, 0);
        return;
    }
    jobs_run(&e->jobs, slice, job, g.n[2]);
}

// One table: the bytes at `base` under transparency `bits`.
void build_table(Engine *e, const uint64_t *bits, uint8_t *base) {
    const Layout &l = e->layout;
    size_t start[HSO_MAX_OCTREE_LEVELS + 2] = {};
    for (uint32_t lv = 1; lv < l.levels; ++lv) start[lv + 1] = start[lv] + size_t(l.conventional[lv].count);
    std::memset(base + start[l.levels] + size_t(l.conventional[l.levels].count), 0, 4);
    // Top down: an octant's byte is its parent's where the parent is transparent (every octant
    // inside a transparent one is transparent), else kTransparent | its own level if it is
    // transparent, else 0.
    for (uint32_t lv = l.levels; lv >= 1; --lv) {
        LevelJob job{e, TransparencyBits{bits}, lv, base + start[lv], lv < l.levels ? base + start[lv + 1] : nullptr};
        run_slices(e, build_slice, &job, l.conventional[lv]);
    }
    // Then the octants none of whose leaves is transparent: marked bottom up, and each octant
    // inside one takes the largest's level, top down.
    for (uint32_t lv = 2; lv <= l.levels; ++lv) {
        VisibleJob job{&l, lv, base + start[lv], base + start[lv - 1]};
        run_slices(e, mark_visible_slice, &job, l.conventional[lv]);
    }
    for (uint32_t lv = l.levels - 1; lv >= 1; --lv) {
        InheritJob job{&l, lv, base + start[lv], base + start[lv + 1]};
        run_slices(e, inherit_visible_slice, &job, l.conventional[lv + 1]);
    }
}

}  // namespace

void build_leaf_levels(Engine *e) {
    const Layout &l = e->layout;
    build_table(e, e->at<const uint64_t>(l.tf_range_bits), e->at<uint8_t>(l.tf_leaf_levels));
    if (e->config.preintegration && !e->tf.labels)  // label tables are never pre-integrated
        build_table(e, e->at<const uint64_t>(l.seg_range_bits), e->at<uint8_t>(l.seg_leaf_levels));
}

}  // namespace hso
