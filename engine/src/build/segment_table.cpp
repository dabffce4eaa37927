// Pre-integration tables: see segment_table.h.
#include "build/segment_table.h"

#include <cmath>

#include "build/bin_ranges.h"

namespace hso {
namespace {

// Extinction of an opacity per reference voxel; an opaque entry stays opaque at any step.
constexpr double kOpaqueExtinction = 1e30;

double extinction(float alpha) { return alpha >= 1.0f ? kOpaqueExtinction : -std::log1p(-double(alpha)); }

// The function the plain classification converges to as the step shrinks: extinction and
// colour interpolated linearly between the caller's entries (its per-step opacities are
// interpolated, and 1 - (1 - alpha)^h -> h tau). Positions are in entries, 0 .. entries - 1.
struct SourceFunction {
    const float *rgba;
    uint32_t entries;

    double tau(uint32_t e) const { return extinction(rgba[4 * e + 3]); }
    // Extinction and colour at position x.
    void at(double x, double *t, double c[3]) const {
        const uint32_t e = x <= 0.0 ? 0u : (x >= double(entries - 1) ? entries - 1 : uint32_t(x));
        const uint32_t e1 = e + 1 < entries ? e + 1 : e;
        const double f = x - double(e) < 0.0 ? 0.0 : (x - double(e) > 1.0 ? 1.0 : x - double(e));
        *t = tau(e) + f * (tau(e1) - tau(e));
        for (int i = 0; i < 3; ++i) c[i] = double(rgba[4 * e + i]) + f * (double(rgba[4 * e1 + i]) - double(rgba[4 * e + i]));
    }
};

// The grid: n nodes over the caller's entries (node m at m * spacing entries; the entries
// themselves when there are kSegmentNodes or fewer), each a point of the source function, and
// the n - 1 cells between them, each the source's mean extinction over the cell and its
// extinction-weighted mean colour: exact integrals of the piecewise linear function, so a
// feature narrower than a cell keeps its optical depth. A segment crossing whole cells then
// has the source's optical depth; inside a cell the extinction is taken as constant.
struct Grid {
    uint32_t n;
    double node_tau[kSegmentNodes], node_colour[kSegmentNodes][3];
    double cell_tau[kSegmentNodes], cell_colour[kSegmentNodes][3];
};

void make_grid(const SourceFunction &src, Grid *g) {
    g->n = src.entries <= kSegmentNodes ? (src.entries < 2 ? 2 : src.entries) : kSegmentNodes;
    const double spacing = src.entries < 2 ? 0.0 : double(src.entries - 1) / double(g->n - 1);
    for (uint32_t m = 0; m < g->n; ++m) src.at(double(m) * spacing, &g->node_tau[m], g->node_colour[m]);
    for (uint32_t m = 0; m + 1 < g->n; ++m) {
        const double x0 = double(m) * spacing, x1 = double(m + 1) * spacing;
        double optical = 0.0, emitted[3] = {0.0, 0.0, 0.0}, mean[3];
        // Pieces between consecutive entry positions, where both functions are linear.
        for (double a = x0; a < x1;) {
            const double next = std::floor(a) + 1.0, b = next < x1 ? next : x1;
            double ta, tb, ca[3], cb[3];
            src.at(a, &ta, ca);
            src.at(b, &tb, cb);
            const double w = b - a;
            optical += w * 0.5 * (ta + tb);
            for (int i = 0; i < 3; ++i)
                emitted[i] += w * (2.0 * ta * ca[i] + ta * cb[i] + tb * ca[i] + 2.0 * tb * cb[i]) / 6.0;
            a = b;
        }
        for (int i = 0; i < 3; ++i) mean[i] = 0.5 * (g->node_colour[m][i] + g->node_colour[m + 1][i]);
        g->cell_tau[m] = x1 > x0 ? optical / (x1 - x0) : 0.5 * (g->node_tau[m] + g->node_tau[m + 1]);
        for (int i = 0; i < 3; ++i) g->cell_colour[m][i] = optical > 0.0 ? emitted[i] / optical : mean[i];
    }
}

Grid grid_of(const Engine &e) {
    Grid g;
    make_grid(SourceFunction{e.at<const float>(e.layout.tf_source), e.tf.entries}, &g);
    return g;
}

}  // namespace

void store_segment_grid(Engine *e) {
    const Grid g = grid_of(*e);
    const uint32_t n = g.n;
    e->tf.segment_nodes = n;
    e->tf.segment_step = 0.0f;
    // A node counts as visible when it has extinction, or when the cell after it has some
    // although neither end does (a feature inside the cell): then every entry among invisible
    // nodes first .. last crosses only cells without extinction and is exactly zero.
    uint32_t *prefix = e->at<uint32_t>(e->layout.seg_node_prefix);
    prefix[0] = 0;
    for (uint32_t m = 0; m < n; ++m) {
        const bool inner = m + 1 < n && g.cell_tau[m] > 0.0 && !(g.node_tau[m + 1] > 0.0);
        prefix[m + 1] = prefix[m] + (g.node_tau[m] > 0.0 || inner);
    }

    // Bins whose every readable node is transparent, in intervals [start, end]. A clear bin
    // continues the previous bin's interval only if their node ranges overlap, so an interval's
    // nodes are contiguous. (Always so for integer voxels, whose bins are adjacent in value;
    // float32's bins 0 and 255 stand for the table's ends, wherever the finite bins fall.)
    uint32_t first[256], last[256];
    bin_node_ranges(e->quantizer, e->tf.lo, e->tf.hi, n, first, last);
    int32_t *interval_of = e->at<int32_t>(e->layout.seg_interval);
    uint32_t interval_end[256], intervals = 0;
    for (uint32_t b = 0; b < 256; ++b) {
        const bool clear = prefix[last[b] + 1] == prefix[first[b]];
        interval_of[b] = -1;
        if (!clear) continue;
        if (b == 0 || interval_of[b - 1] < 0 || first[b] > last[b - 1]) {
            if (intervals < kSegmentIntervalStarts) e->tf.segment_interval_start[intervals] = int32_t(b);
            interval_end[intervals++] = b;
        }
        interval_of[b] = int32_t(intervals - 1);
        interval_end[intervals - 1] = b;
    }
    // For the distance map, which cannot tell intervals apart: the interval holding the most
    // level-2 octants (the leaf level if that is all there is).
    uint64_t held[256] = {};
    const uint32_t level = e->layout.levels < 2 ? e->layout.levels : 2;
    const RangeNode *octants = e->conventional(level);
    for (uint64_t i = 0; i < e->layout.conventional[level].count; ++i) {
        const int32_t k = interval_of[octants[i].lo];
        if (k >= 0 && octants[i].hi <= interval_end[k]) ++held[k];
    }
    e->tf.segment_intervals = intervals;
    int32_t chosen = -1;
    for (uint32_t k = 0; k < intervals; ++k)
        if (chosen < 0 || held[k] > held[chosen]) chosen = int32_t(k);

    uint32_t bin_prefix[257];
    bin_prefix[0] = 0;
    // A range is skippable when it lies in one interval (not merely in clear bins: two adjacent
    // clear bins may be different intervals, see above).
    uint64_t *range_bits = e->at<uint64_t>(e->layout.seg_range_bits);
    for (uint32_t word = 0; word < 1024; ++word) {
        uint64_t w = 0;
        for (uint32_t bit = 0; bit < 64; ++bit) {
            const uint32_t key = word * 64 + bit, lo = key & 255, hi = key >> 8;
            w |= uint64_t(lo <= hi && interval_of[lo] >= 0 && interval_of[lo] == interval_of[hi]) << bit;
        }
        range_bits[word] = w;
    }
    for (uint32_t b = 0; b < 256; ++b) bin_prefix[b + 1] = bin_prefix[b] + (chosen < 0 || interval_of[b] != chosen);
    fill_range_bits(bin_prefix, e->at<uint64_t>(e->layout.seg_dm_bits));
}

void bake_segments_for_step(Engine *e, float step) {
    if (e->tf.segment_step == step) return;
    const Grid g = grid_of(*e);
    const uint32_t n = g.n;
    float *rows = e->at<float>(e->layout.seg_rows);
    auto row = [&](uint32_t i, uint32_t j) { return rows + kSegmentEntryFloats * (size_t(i) * n + j); };
    // Stores a premultiplied colour as the plain table's kind: not premultiplied.
    auto put = [&](uint32_t i, uint32_t j, const double colour[3], double alpha) {
        float *r = row(i, j);
        for (int c = 0; c < 3; ++c) r[c] = alpha > 0.0 ? float(colour[c] / alpha) : 0.0f;
        r[3] = float(alpha);
    };
    for (uint32_t m = 0; m < n; ++m) {
        const double alpha = -std::expm1(-g.node_tau[m] * double(step));
        const double premultiplied[3] = {alpha * g.node_colour[m][0], alpha * g.node_colour[m][1],
                                         alpha * g.node_colour[m][2]};
        put(m, m, premultiplied, alpha);
    }
    double cell_alpha[kSegmentNodes];
    for (uint32_t d = 1; d < n; ++d) {
        // A segment spanning d cells spends step / d of its length in each.
        const double share = double(step) / double(d);
        for (uint32_t m = 0; m + 1 < n; ++m) cell_alpha[m] = -std::expm1(-g.cell_tau[m] * share);
        for (uint32_t i = 0; i + d < n; ++i) {
            double up[4] = {0.0, 0.0, 0.0, 0.0}, down[4] = {0.0, 0.0, 0.0, 0.0};  // premultiplied
            for (uint32_t s = 0; s < d; ++s) {
                const uint32_t a = i + s, b = i + d - 1 - s;  // i -> i + d, and back
                const double wa = (1.0 - up[3]) * cell_alpha[a], wb = (1.0 - down[3]) * cell_alpha[b];
                for (int c = 0; c < 3; ++c) {
                    up[c] += wa * g.cell_colour[a][c];
                    down[c] += wb * g.cell_colour[b][c];
                }
                up[3] += wa;
                down[3] += wb;
            }
            put(i, i + d, up, up[3]);
            put(i + d, i, down, down[3]);
        }
    }
    e->tf.segment_step = step;
}

SegmentClassifier make_segment_classifier(const Engine &e) {
    SegmentClassifier c;
    c.rows = e.at<const float>(e.layout.seg_rows);
    c.n = int32_t(e.tf.segment_nodes);
    c.last_f = float(c.n - 1);
    c.lo = e.tf.lo;
    c.scale = float(double(c.n - 1) / (double(e.tf.hi) - double(e.tf.lo)));
    c.node_prefix = e.at<const uint32_t>(e.layout.seg_node_prefix);
    return c;
}

}  // namespace hso
