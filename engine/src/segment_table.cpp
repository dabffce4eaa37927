// Pre-integration tables: see segment_table.h.
#include "segment_table.h"

#include <cmath>

#include "transfer_function.h"

namespace hso {
namespace {

// Extinction of an opacity per reference voxel; an opaque entry stays opaque at any step.
constexpr double kOpaqueExtinction = 1e30;

double extinction(float alpha) { return alpha >= 1.0f ? kOpaqueExtinction : -std::log1p(-double(alpha)); }

// Nodes of the grid: (r, g, b, tau) each, from the caller's table.
uint32_t resample_nodes(const float *source, uint32_t entries, float *nodes) {
    if (entries <= kSegmentNodes) {
        const uint32_t n = entries < 2 ? 2 : entries;
        for (uint32_t m = 0; m < n; ++m) {
            const float *s = source + 4 * (m < entries ? m : entries - 1);
            for (int c = 0; c < 3; ++c) nodes[4 * m + c] = s[c];
            nodes[4 * m + 3] = float(extinction(s[3]));
        }
        return n;
    }
    // Node m sits at entry position m * spacing and stands for [m - 1/2, m + 1/2] spacings;
    // entry e for [e - 1/2, e + 1/2]. Each node takes the entries by overlap.
    const uint32_t n = kSegmentNodes;
    const double spacing = double(entries - 1) / double(n - 1);
    for (uint32_t m = 0; m < n; ++m) {
        const double lo = (double(m) - 0.5) * spacing, hi = (double(m) + 0.5) * spacing;
        double weight = 0.0, tau = 0.0, colour[3] = {0.0, 0.0, 0.0}, plain[3] = {0.0, 0.0, 0.0};
        const double first = std::floor(lo + 0.5), last = std::ceil(hi - 0.5);
        for (double e = first < 0.0 ? 0.0 : first; e <= last && e < double(entries); e += 1.0) {
            const double a = e - 0.5 > lo ? e - 0.5 : lo, b = e + 0.5 < hi ? e + 0.5 : hi;
            if (!(b > a)) continue;
            const float *s = source + 4 * uint32_t(e);
            const double w = b - a, t = extinction(s[3]);
            weight += w;
            tau += w * t;
            for (int c = 0; c < 3; ++c) {
                colour[c] += w * t * s[c];
                plain[c] += w * s[c];
            }
        }
        for (int c = 0; c < 3; ++c) nodes[4 * m + c] = float(tau > 0.0 ? colour[c] / tau : plain[c] / weight);
        nodes[4 * m + 3] = float(tau / weight);
    }
    return n;
}

}  // namespace

void store_segment_grid(Engine *e) {
    float *nodes = e->at<float>(e->layout.seg_nodes);
    const uint32_t n = resample_nodes(e->at<const float>(e->layout.tf_source), e->tf.entries, nodes);
    e->tf.segment_nodes = n;
    e->tf.segment_step = 0.0f;
    uint32_t *prefix = e->at<uint32_t>(e->layout.seg_node_prefix);
    prefix[0] = 0;
    for (uint32_t m = 0; m < n; ++m) prefix[m + 1] = prefix[m] + (nodes[4 * m + 3] > 0.0f);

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
        if (b == 0 || interval_of[b - 1] < 0 || first[b] > last[b - 1]) interval_end[intervals++] = b;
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
    const uint32_t n = e->tf.segment_nodes;
    const float *nodes = e->at<const float>(e->layout.seg_nodes);
    float *rows = e->at<float>(e->layout.seg_rows);
    auto row = [&](uint32_t i, uint32_t j) { return rows + kSegmentEntryFloats * (size_t(i) * n + j); };
    // Stores a premultiplied colour as the plain table's kind: not premultiplied.
    auto put = [&](uint32_t i, uint32_t j, const double colour[3], double alpha) {
        float *r = row(i, j);
        for (int c = 0; c < 3; ++c) r[c] = alpha > 0.0 ? float(colour[c] / alpha) : 0.0f;
        r[3] = float(alpha);
    };
    // Cells between nodes m and m + 1: mean extinction, extinction-weighted colour.
    double cell_tau[kSegmentNodes], cell_colour[kSegmentNodes][3], cell_alpha[kSegmentNodes];
    for (uint32_t m = 0; m < n; ++m) {
        const double t = nodes[4 * m + 3], alpha = -std::expm1(-t * double(step));
        const double premultiplied[3] = {alpha * nodes[4 * m], alpha * nodes[4 * m + 1], alpha * nodes[4 * m + 2]};
        put(m, m, premultiplied, alpha);
        if (m + 1 == n) continue;
        const double u = nodes[4 * (m + 1) + 3];
        cell_tau[m] = 0.5 * (t + u);
        for (int c = 0; c < 3; ++c) {
            const double a = nodes[4 * m + c], b = nodes[4 * (m + 1) + c];
            cell_colour[m][c] = t + u > 0.0 ? (t * a + u * b) / (t + u) : 0.5 * (a + b);
        }
    }
    for (uint32_t d = 1; d < n; ++d) {
        // A segment spanning d cells spends step / d of its length in each.
        const double share = double(step) / double(d);
        for (uint32_t m = 0; m + 1 < n; ++m) cell_alpha[m] = -std::expm1(-cell_tau[m] * share);
        for (uint32_t i = 0; i + d < n; ++i) {
            double up[4] = {0.0, 0.0, 0.0, 0.0}, down[4] = {0.0, 0.0, 0.0, 0.0};  // premultiplied
            for (uint32_t s = 0; s < d; ++s) {
                const uint32_t a = i + s, b = i + d - 1 - s;  // i -> i + d, and back
                const double wa = (1.0 - up[3]) * cell_alpha[a], wb = (1.0 - down[3]) * cell_alpha[b];
                for (int c = 0; c < 3; ++c) {
                    up[c] += wa * cell_colour[a][c];
                    down[c] += wb * cell_colour[b][c];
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
