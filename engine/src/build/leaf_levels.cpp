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
    const uint8_t own = uint8_t(job.level);
    for (uint32_t j = 0; j < g.n[1]; ++j) {
        const size_t row = size_t(octant_linear(g.n, 0, j, k));
        const RangeNode *node = nodes + row;
        uint8_t *out = job.out + row;
        if (job.level == l.levels) {
            for (uint32_t i = 0; i < g.n[0]; ++i) out[i] = job.transparent.empty(node[i]) ? own : 0;
            continue;
        }
        // Two octants per parent along x: the parent's byte where it is transparent, else each
        // one's own test.
        const uint8_t *in = job.parent + octant_linear(l.conventional[job.level + 1].n, 0, j >> 1, k >> 1);
        for (uint32_t i = 0; i < g.n[0]; i += 2) {
            const uint8_t v = in[i >> 1];
            const bool pair = i + 1 < g.n[0];
            if (v != 0) {
                out[i] = v;
                if (pair) out[i + 1] = v;
                continue;
            }
            out[i] = job.transparent.empty(node[i]) ? own : 0;
            if (pair) out[i + 1] = job.transparent.empty(node[i + 1]) ? own : 0;
        }
    }
}

// One table: the bytes at `base` under transparency `bits`.
void build_table(Engine *e, const uint64_t *bits, uint8_t *base) {
    const Layout &l = e->layout;
    size_t start[HSO_MAX_OCTREE_LEVELS + 2] = {};
    for (uint32_t lv = 1; lv < l.levels; ++lv) start[lv + 1] = start[lv] + size_t(l.conventional[lv].count);
    std::memset(base + start[l.levels] + size_t(l.conventional[l.levels].count), 0, 4);
    // Top down: an octant's byte is its parent's where the parent is transparent (every octant
    // inside a transparent one is transparent), else its own level if it is transparent, else 0.
    for (uint32_t lv = l.levels; lv >= 1; --lv) {
        LevelJob job{e, TransparencyBits{bits}, lv, base + start[lv], lv < l.levels ? base + start[lv + 1] : nullptr};
        jobs_run(&e->jobs, build_slice, &job, l.conventional[lv].n[2]);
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
