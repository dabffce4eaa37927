// Builders for the value range, C and the distance templates (see octree_build.h).
#include "build/octree_build.h"

#include <type_traits>

#include "arena/job_system.h"
#include "base/octree_index.h"
#include "base/volume.h"
#include "octree/float_range.h"

namespace hso {
namespace {

template <class T>
void scan_slice(void *raw, uint32_t z, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const VolumeView v(e->config.volume);
    WorkerScratch *s = e->scratch(worker);
    T lo = v.row_at<T>(0, int32_t(z))[0], hi = lo;  // in T, so the loop vectorises
    for (int32_t y = 0; y < v.dim[1]; ++y) {
        const T *row = v.row_at<T>(y, int32_t(z));
        for (int32_t x = 0; x < v.dim[0]; ++x) {
            lo = row[x] < lo ? row[x] : lo;
            hi = row[x] > hi ? row[x] : hi;
        }
    }
    s->value_min = int32_t(lo) < s->value_min ? int32_t(lo) : s->value_min;
    s->value_max = int32_t(hi) > s->value_max ? int32_t(hi) : s->value_max;
}

// float32: the finite voxels' range only (NaN and inf have no place on the bins' scale).
void scan_slice_float(void *raw, uint32_t z, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const VolumeView v(e->config.volume);
    WorkerScratch *s = e->scratch(worker);
    FloatRange r;
    r.lo = s->float_min;
    r.hi = s->float_max;
    for (int32_t y = 0; y < v.dim[1]; ++y) {
        const float *row = v.row_at<float>(y, int32_t(z));
        for (int32_t x = 0; x < v.dim[0]; ++x) r.add(row[x]);
    }
    s->float_min = r.lo;
    s->float_max = r.hi;
}

// Leaf octant (i, j, k) covers cells [2i, 2i + 2) and so voxels 2i .. 2i + 2 (clamped). A row
// of leaves (j, k): each voxel column's range over the row's (up to) 3 x 3 voxel rows first,
// then each leaf's range over 3 columns.
template <class T>
void build_leaf_row(Engine *e, const VolumeView &v, uint32_t j, uint32_t k, uint32_t worker) {
    const LevelGrid &g = e->layout.conventional[1];
    const int32_t nx = v.dim[0];
    // Rows of T, not int32: SSE2 has byte and signed-16-bit min/max, so this vectorises.
    T *lo = reinterpret_cast<T *>(e->build_rows(worker)), *hi = lo + nx;
    const T *first_row = v.row_at<T>(int32_t(2 * j), int32_t(2 * k));
    for (int32_t x = 0; x < nx; ++x) lo[x] = hi[x] = first_row[x];
    const int32_t y0 = int32_t(2 * j), y1 = y0 + 2 < v.dim[1] ? y0 + 2 : v.dim[1] - 1;
    const int32_t z0 = int32_t(2 * k), z1 = z0 + 2 < v.dim[2] ? z0 + 2 : v.dim[2] - 1;
    for (int32_t z = z0; z <= z1; ++z)
        for (int32_t y = y0; y <= y1; ++y) {
            const T *row = v.row_at<T>(y, z);
            for (int32_t x = 0; x < nx; ++x) {
                lo[x] = row[x] < lo[x] ? row[x] : lo[x];
                hi[x] = row[x] > hi[x] ? row[x] : hi[x];
            }
        }
    RangeNode *out = e->conventional(1) + octant_linear(g.n, 0, j, k);
    uint32_t i = 0;
    if constexpr (std::is_same_v<T, uint8_t>) {
        // uint8's bins are its values (Quantizer{0, 256}): the leaves whose three columns all lie
        // in the row, in a loop the compiler vectorises; the last one or two below.
        const uint32_t inside = nx >= 3 ? uint32_t(nx - 1) / 2 : 0;
        uint8_t *node = reinterpret_cast<uint8_t *>(out);
        for (; i < inside; ++i) {
            const uint8_t a = lo[2 * i], b = lo[2 * i + 1], c = lo[2 * i + 2];
            const uint8_t p = hi[2 * i], q = hi[2 * i + 1], r = hi[2 * i + 2];
            const uint8_t ab = a < b ? a : b, pq = p > q ? p : q;
            node[2 * i] = ab < c ? ab : c;
            node[2 * i + 1] = pq > r ? pq : r;
        }
    }
    const BinDivider bin(e->quantizer);
    for (; i < g.n[0]; ++i) {
        const int32_t x0 = int32_t(2 * i), x1 = x0 + 2 < nx ? x0 + 2 : nx - 1;
        int32_t l = int32_t(lo[x0]), h = int32_t(hi[x0]);
        for (int32_t x = x0 + 1; x <= x1; ++x) {
            l = int32_t(lo[x]) < l ? int32_t(lo[x]) : l;
            h = int32_t(hi[x]) > h ? int32_t(hi[x]) : h;
        }
        out[i] = RangeNode{bin(l), bin(h)};
    }
}

// One item is a slice of leaves (k): whole slices, because a row is a few hundred nanoseconds
// of work, about what handing out an item costs two workers (the atomic counter's cache line
// moves between them).
template <class T>
void build_leaf_slice(void *raw, uint32_t k, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const VolumeView v(e->config.volume);
    for (uint32_t j = 0; j < e->layout.conventional[1].n[1]; ++j) build_leaf_row<T>(e, v, j, k, worker);
}

// The same for float32 voxels, one leaf at a time over its (up to) 3 x 3 x 3 voxels: the column
// trick above compares with <, which a NaN would silently fool. float_range.h has the rule.
void build_leaf_row_float(const Engine *e, const VolumeView &v, uint32_t j, uint32_t k) {
    const LevelGrid &g = e->layout.conventional[1];
    const int32_t y0 = int32_t(2 * j), y1 = y0 + 2 < v.dim[1] ? y0 + 2 : v.dim[1] - 1;
    const int32_t z0 = int32_t(2 * k), z1 = z0 + 2 < v.dim[2] ? z0 + 2 : v.dim[2] - 1;
    RangeNode *out = e->conventional(1) + octant_linear(g.n, 0, j, k);
    const Quantizer q = e->quantizer;
    for (uint32_t i = 0; i < g.n[0]; ++i) {
        const int32_t x0 = int32_t(2 * i), x1 = x0 + 2 < v.dim[0] ? x0 + 2 : v.dim[0] - 1;
        FloatRange r;
        for (int32_t z = z0; z <= z1; ++z)
            for (int32_t y = y0; y <= y1; ++y) {
                const float *row = v.row_at<float>(y, z);
                for (int32_t x = x0; x <= x1; ++x) r.add(row[x]);
            }
        out[i] = float_node(q, r);
    }
}

void build_leaf_slice_float(void *raw, uint32_t k, uint32_t) {
    const Engine *e = static_cast<const Engine *>(raw);
    const VolumeView v(e->config.volume);
    for (uint32_t j = 0; j < e->layout.conventional[1].n[1]; ++j) build_leaf_row_float(e, v, j, k);
}

// Runs the job instantiated for the engine's voxel type.
void run_typed(Engine *e, JobFunction u8, JobFunction u16, JobFunction s16, JobFunction f32, uint32_t items) {
    switch (e->config.volume.type) {
        case HSO_VOXEL_UINT16: jobs_run(&e->jobs, u16, e, items); break;
        case HSO_VOXEL_INT16: jobs_run(&e->jobs, s16, e, items); break;
        case HSO_VOXEL_FLOAT32: jobs_run(&e->jobs, f32, e, items); break;
        default: jobs_run(&e->jobs, u8, e, items); break;
    }
}

// Combines child octants of `from` into `to`: to(i, j, k) is the union of the children
// (2i + a + shift, 2j + b + shift, 2k + c + shift), a, b, c in {0, 1}, that exist. shift 0 is
// the conventional parent (eq. 1), shift 1 the half-skewed one (eq. 2).
struct MergeJob {
    const RangeNode *from;
    const LevelGrid *from_grid;
    RangeNode *to;
    const LevelGrid *to_grid;
    uint32_t shift;
};

// Parents (i, j, k) all of whose eight children exist, i from 0 to `count`: the four child rows'
// nodes (x = 2 i + shift and the next) in one branch-free loop.
void merge_full_row(const uint8_t *const rows[4], uint32_t shift, uint32_t count, uint8_t *out) {
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t x = 2 * (2 * i + shift);  // the first child's byte
        uint8_t lo = rows[0][x], hi = rows[0][x + 1];
        for (int r = 0; r < 4; ++r)
            for (uint32_t a = 0; a < 4; a += 2) {
                lo = rows[r][x + a] < lo ? rows[r][x + a] : lo;
                hi = rows[r][x + a + 1] > hi ? rows[r][x + a + 1] : hi;
            }
        out[2 * i] = lo;
        out[2 * i + 1] = hi;
    }
}

void merge_slab(void *raw, uint32_t k, uint32_t) {
    const MergeJob &m = *static_cast<const MergeJob *>(raw);
    const uint32_t *fn = m.from_grid->n, *tn = m.to_grid->n;
    // Parents whose children all exist along x (2 i + 1 + shift < fn[0]).
    const uint32_t full_x = fn[0] > m.shift ? (fn[0] - m.shift) / 2 : 0;
    const bool full_z = 2 * k + 1 + m.shift < fn[2];
    for (uint32_t j = 0; j < tn[1]; ++j) {
        uint32_t first = 0;
        if (full_z && 2 * j + 1 + m.shift < fn[1]) {
            const uint32_t y = 2 * j + m.shift, z = 2 * k + m.shift;
            const uint8_t *rows[4];
            for (uint32_t r = 0; r < 4; ++r)
                rows[r] = reinterpret_cast<const uint8_t *>(m.from + octant_linear(fn, 0, y + (r & 1), z + (r >> 1)));
            first = full_x < tn[0] ? full_x : tn[0];
            merge_full_row(rows, m.shift, first, reinterpret_cast<uint8_t *>(m.to + octant_linear(tn, 0, j, k)));
        }
        for (uint32_t i = first; i < tn[0]; ++i) {
            uint8_t lo = 255, hi = 0;
            for (uint32_t c = 0; c < 2; ++c) {
                const uint32_t z = 2 * k + c + m.shift;
                if (z >= fn[2]) break;
                for (uint32_t b = 0; b < 2; ++b) {
                    const uint32_t y = 2 * j + b + m.shift;
                    if (y >= fn[1]) break;
                    for (uint32_t a = 0; a < 2; ++a) {
                        const uint32_t x = 2 * i + a + m.shift;
                        if (x >= fn[0]) break;
                        const RangeNode n = m.from[octant_linear(fn, x, y, z)];
                        lo = n.lo < lo ? n.lo : lo;
                        hi = n.hi > hi ? n.hi : hi;
                    }
                }
            }
            m.to[octant_linear(tn, i, j, k)] = RangeNode{lo, hi};
        }
    }
}

void merge_level(Engine *e, const RangeNode *from, const LevelGrid &from_grid, RangeNode *to,
                 const LevelGrid &to_grid, uint32_t shift) {
    MergeJob m{from, &from_grid, to, &to_grid, shift};
    jobs_run(&e->jobs, merge_slab, &m, to_grid.n[2]);
}

}  // namespace

void scan_value_range(Engine *e) {
    for (uint32_t w = 0; w < e->config.workers; ++w) {
        e->scratch(w)->value_min = INT32_MAX;
        e->scratch(w)->value_max = INT32_MIN;
        e->scratch(w)->float_min = FLT_MAX;
        e->scratch(w)->float_max = -FLT_MAX;
    }
    run_typed(e, scan_slice<uint8_t>, scan_slice<uint16_t>, scan_slice<int16_t>, scan_slice_float,
              e->config.volume.dims[2]);
    if (e->config.volume.type == HSO_VOXEL_FLOAT32) {
        float lo = FLT_MAX, hi = -FLT_MAX;
        for (uint32_t w = 0; w < e->config.workers; ++w) {
            lo = e->scratch(w)->float_min < lo ? e->scratch(w)->float_min : lo;
            hi = e->scratch(w)->float_max > hi ? e->scratch(w)->float_max : hi;
        }
        if (lo > hi) lo = hi = 0.0f;  // no finite voxel at all
        e->value_min = e->value_max = 0;
        e->float_min = lo;
        e->float_max = hi;
        Quantizer q;
        q.is_float = true;
        q.fbase = double(lo);
        const double span = double(hi) - double(lo);  // <= 2 FLT_MAX: no overflow in double
        q.fspan = span > 0.0 ? span : 1.0;
        q.fscale = 254.0 / q.fspan;  // bins 1 .. 254 (Quantizer::bin_float, edge)
        e->quantizer = q;
        return;
    }
    int32_t lo = INT32_MAX, hi = INT32_MIN;
    for (uint32_t w = 0; w < e->config.workers; ++w) {
        lo = e->scratch(w)->value_min < lo ? e->scratch(w)->value_min : lo;
        hi = e->scratch(w)->value_max > hi ? e->scratch(w)->value_max : hi;
    }
    e->value_min = lo;
    e->value_max = hi;
    if (e->config.volume.type == HSO_VOXEL_UINT8)
        e->quantizer = Quantizer{0, 256};
    else
        e->quantizer = Quantizer{lo, uint32_t(hi - lo) + 1};
}

void build_conventional_octree(Engine *e) {
    const LevelGrid &leaves = e->layout.conventional[1];
    run_typed(e, build_leaf_slice<uint8_t>, build_leaf_slice<uint16_t>, build_leaf_slice<int16_t>,
              build_leaf_slice_float, leaves.n[2]);
    for (uint32_t level = 2; level <= e->layout.levels; ++level)
        merge_level(e, e->conventional(level - 1), e->layout.conventional[level - 1],
                    e->conventional(level), e->layout.conventional[level], 0);
}

void build_half_skewed_octree(Engine *e) {
    for (uint32_t level = 2; level <= e->layout.levels; ++level)
        merge_level(e, e->conventional(level - 1), e->layout.conventional[level - 1],
                    e->skewed(level), e->layout.skewed[level], 1);
}

void build_distance_templates(Engine *e) {
    for (uint32_t level = 1; level <= e->layout.levels; ++level) {
        uint16_t *t = e->at<uint16_t>(e->layout.templates[level]);
        const uint32_t w = octant_width(level);
        for (size_t j = 0; j < e->layout.template_stride[level]; ++j)
            t[j] = j < w ? template_distance(w, uint32_t(j)) : 0;
    }
}

void describe_lane_octree(Engine *e) {
    LaneOctree &t = e->lane_octree;
    t = LaneOctree{};
    for (int i = 0; i < 16; ++i)
        t.c_n0[i] = t.c_n1[i] = t.c_offset[i] = t.h_n0[i] = t.h_n1[i] = t.h_offset[i] = t.template_offset[i] = 0;
    const uint32_t top = e->layout.levels;
    if (top < 1 || top > 16) return;
    t.nodes = e->at<const unsigned char>(e->layout.conventional[1].offset);
    t.templates = e->at<const unsigned char>(e->layout.templates[1]);
    // One level of C or H into the tables; false if its nodes lie beyond a 31-bit offset.
    const auto place = [&](const LevelGrid &lv, uint32_t i, int32_t *n0, int32_t *n1, int32_t *offset) {
        const int64_t first = e->at<const unsigned char>(lv.offset) - t.nodes;
        const int64_t end = first + 2 * int64_t(lv.n[0]) * lv.n[1] * lv.n[2];
        if (first < 0 || end >= (int64_t(1) << 31)) return false;
        n0[i] = int32_t(lv.n[0]);
        n1[i] = int32_t(lv.n[1]);
        offset[i] = int32_t(first);
        return true;
    };
    for (uint32_t l = 1; l <= top; ++l) {
        if (!place(e->layout.conventional[l], l - 1, t.c_n0, t.c_n1, t.c_offset)) return;
        if (l >= 2 && !place(e->layout.skewed[l], l - 1, t.h_n0, t.h_n1, t.h_offset)) return;
        const int64_t to = e->at<const unsigned char>(e->layout.templates[l]) - t.templates;
        if (to < 0 || to >= (int64_t(1) << 30)) return;
        t.template_offset[l - 1] = int32_t(to);
    }
    t.usable = true;
}

}  // namespace hso
