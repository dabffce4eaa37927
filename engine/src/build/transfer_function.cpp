// Transfer-function tables: see transfer_function.h.
#include "build/transfer_function.h"

#include <cmath>
#include <cstring>

#include "build/segment_table.h"

namespace hso {

namespace {

hso_status validate_entries(const hso_transfer_function_desc *tf) {
    for (uint32_t i = 0; i < 4 * tf->entry_count; ++i) {
        const float v = tf->rgba[i];
        if (!(v >= 0.0f && v <= 1.0f)) return HSO_ERROR_INVALID_TRANSFER_FUNCTION;  // NaN too
    }
    return HSO_OK;
}

// Label tables: bin b is transparent when no whole value it can hold is a label of opacity > 0.
// Integer bins hold exactly the whole values lowest(b) .. highest(b) (their edges are exact in
// double); float bins 1 .. 254 hold values in [edge(b), edge(b + 1)], widened here by far more
// than the double rounding of bin_float and the edges; bins 0 and 255 (NaN, +-inf) no label.
// Widening only keeps more octants, never fewer.
void label_bins(const Quantizer &q, uint32_t n, const uint32_t *entry_prefix, uint32_t *bin_prefix) {
    const double delta = q.magnitude() * std::ldexp(1.0, -20) + std::ldexp(1.0, -120), top = double(n - 1);
    bin_prefix[0] = 0;
    for (uint32_t b = 0; b < 256; ++b) {
        bool visible = false;
        if (!q.is_float || (b > 0 && b < 255)) {
            const double v0 = q.is_float ? std::ceil(q.edge(b) - delta) : q.lowest(b);
            const double v1 = q.is_float ? std::floor(q.edge(b + 1) + delta) : q.highest(b);
            if (v1 >= 0.0 && v0 <= top && v0 <= v1) {
                const uint32_t first = v0 < 0.0 ? 0u : uint32_t(v0), last = v1 > top ? n - 1 : uint32_t(v1);
                visible = entry_prefix[last + 1] != entry_prefix[first];
            }
        }
        bin_prefix[b + 1] = bin_prefix[b] + visible;
    }
}

}  // namespace

hso_status validate_transfer_function(const hso_transfer_function_desc *tf) {
    if (!tf || !tf->rgba) return HSO_ERROR_NULL_POINTER;
    if (tf->entry_count < 1 || tf->entry_count > HSO_MAX_TRANSFER_FUNCTION_ENTRIES || tf->labels > 1)
        return HSO_ERROR_INVALID_TRANSFER_FUNCTION;
    if (tf->labels) return validate_entries(tf);  // a label table has no window
    if (!std::isfinite(tf->window_lo) || !std::isfinite(tf->window_hi) ||
        !(tf->window_hi > tf->window_lo))
        return HSO_ERROR_INVALID_TRANSFER_FUNCTION;
    // The scale (entries - 1) / (hi - lo) must be finite in float.
    if (!std::isfinite(float(tf->entry_count - 1) / (tf->window_hi - tf->window_lo)))
        return HSO_ERROR_INVALID_TRANSFER_FUNCTION;
    return validate_entries(tf);
}

void store_transfer_function(Engine *e, const hso_transfer_function_desc *tf) {
    const uint32_t n = tf->entry_count;
    float *source = e->at<float>(e->layout.tf_source);
    std::memcpy(source, tf->rgba, sizeof(float) * 4 * n);
    e->tf.set = true;
    e->tf.entries = n;
    e->tf.labels = tf->labels == 1;
    // A label table's window is ignored: a harmless one keeps the scalar classifier defined.
    e->tf.lo = e->tf.labels ? 0.0f : tf->window_lo;
    e->tf.hi = e->tf.labels ? 1.0f : tf->window_hi;
    e->tf.baked_step = 0.0f;

    uint32_t *entry_prefix = e->at<uint32_t>(e->layout.tf_entry_prefix);
    entry_prefix[0] = 0;
    for (uint32_t i = 0; i < n; ++i) entry_prefix[i + 1] = entry_prefix[i] + (source[4 * i + 3] > 0.0f);

    uint32_t *bin_prefix = e->at<uint32_t>(e->layout.tf_bin_prefix);
    if (e->tf.labels) {
        label_bins(e->quantizer, n, entry_prefix, bin_prefix);
    } else {
        uint32_t first[256], last[256];
        bin_node_ranges(e->quantizer, tf->window_lo, tf->window_hi, n, first, last);
        bin_prefix[0] = 0;
        for (uint32_t b = 0; b < 256; ++b)
            bin_prefix[b + 1] = bin_prefix[b] + (entry_prefix[last[b] + 1] != entry_prefix[first[b]]);
    }
    fill_range_bits(bin_prefix, e->at<uint64_t>(e->layout.tf_range_bits));
    // Label tables are never pre-integrated (hso_render refuses), so they need no segment grid.
    if (e->config.preintegration && !e->tf.labels) store_segment_grid(e);
}

void bake_for_step(Engine *e, float step) {
    if (e->tf.baked_step == step) return;
    const float *source = e->at<float>(e->layout.tf_source);
    float *rows = e->at<float>(e->layout.tf_baked);
    for (uint32_t i = 0; i < e->tf.entries; ++i) {
        const float *s = source + 4 * i;
        float *b = rows + kTableRowFloats * i;
        b[0] = s[0];
        b[1] = s[1];
        b[2] = s[2];
        // Exactly 0 stays exactly 0 (what transparency means), exactly 1 stays 1; log1p/expm1
        // keep tiny opacities from rounding away.
        b[3] = s[3] >= 1.0f ? 1.0f : float(-std::expm1(double(step) * std::log1p(-double(s[3]))));
    }
    // Each row's difference to the next row (0 after the last): classify.h.
    for (uint32_t i = 0; i < e->tf.entries; ++i) {
        float *b = rows + kTableRowFloats * i;
        const float *next = i + 1 < e->tf.entries ? b + kTableRowFloats : b;
        for (int c = 0; c < 4; ++c) b[4 + c] = next[c] - b[c];
    }
    e->tf.baked_step = step;
}

Classifier make_classifier(const Engine &e) {
    Classifier c;
    c.rows = e.at<const float>(e.layout.tf_baked);
    c.last = int32_t(e.tf.entries) - 1;
    c.last_f = float(c.last);
    c.opaque_prefix = e.at<const uint32_t>(e.layout.tf_entry_prefix);
    c.lo = e.tf.lo;
    c.scale = float(double(e.tf.entries - 1) / (double(e.tf.hi) - double(e.tf.lo)));
    return c;
}

}  // namespace hso
