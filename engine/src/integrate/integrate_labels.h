// The label-map integrator (hso_transfer_function_desc.labels, hso.h LABEL MAPS): what
// integrate.h does for scalars, for a volume of integer labels. Each lattice point takes the value
// of its nearest voxel (never a blend of labels), which selects one baked table row as it is, or
// nothing when the value is no label of the table; shading lights the point by the gradient of
// its own label's indicator field [voxel == label], so the boundary between any two labels is
// lit. Kept apart from integrate_run so the scalar compositing loop stays as it is.
//
// The SIMD levels compute the lattice positions, the nearest voxel's index and the shading
// (indicator blends, gradient, headlight) on W lanes with the scalar reference's float
// operations in its order, look the labels up lane by lane and composite the visible lanes one
// after the other, so every level gives the reference's bits and counts exactly its samples.
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "setup/kernel_types.h"

namespace hso {

// Nearest voxel index on one axis: round half up of p, clamped to [0, dim - 1]. f = p - c0 is
// exact (c0 <= p < c0 + 1, or f clamped to 0 below the first voxel), so f >= 1/2 is exactly
// p >= c0 + 1/2; the voxel is one of the two filter_axis blends.
HSO_INLINE int32_t nearest_index(float p, int32_t dim) {
    const FilterAxis a = filter_axis(p, dim);
    return a.f >= 0.5f ? a.c1 : a.c0;
}

// The label of voxel value v, or -1 when v is no entry of an n-entry table (float: not a whole
// number in [0, n), NaN and infinities included).
template <class T>
HSO_INLINE int32_t label_of(T v, int32_t n) {
    if constexpr (__is_same(T, float)) {
        return v >= 0.0f && v < float(n) && __builtin_floorf(v) == v ? int32_t(v) : -1;
    } else {
        const int32_t i = int32_t(v);
        return i >= 0 && i < n ? i : -1;
    }
}

// The trilinear blend at p of the indicator field [voxel == label] (volume.h, blend_trilinear).
template <class T>
HSO_INLINE float indicator_trilinear(const VolumeView &v, const float p[3], int32_t label) {
    return blend_trilinear<T>(v, p, [label](T value) { return label_of<T>(value, label + 1) == label ? 1.0f : 0.0f; });
}

// Classifies, shades and composites lattice point p whose nearest voxel holds `label` (>= 0).
// Shaded if `shade`. True when the ray is terminated.
template <class T>
HSO_INLINE bool composite_label(const RenderSetup &rs, const Ray &ray, const float p[3], int32_t label,
                                RayAccum &acc, bool shade) {
    const float *row = rs.classifier.rows + kTableRowFloats * uint32_t(label);
    const float alpha = row[3];
    if (alpha == 0.0f) return false;
    float c[3] = {row[0], row[1], row[2]};
    if (shade) {
        float g[3];
        for (int a = 0; a < 3; ++a) {
            float q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
            q0[a] -= 1.0f;
            q1[a] += 1.0f;
            g[a] = (indicator_trilinear<T>(rs.volume, q1, label) - indicator_trilinear<T>(rs.volume, q0, label)) *
                   rs.gradient_scale[a];
        }
        float specular;
        const float k = headlight(ray.view, g, &specular);
        for (int i = 0; i < 3; ++i) c[i] = lit(c[i], k, specular);
    }
    return composite(rs, c, alpha, acc);
}

template <class T>
HSO_INLINE bool integrate_labels_scalar(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                        WorkerCounters &counters, int64_t *stop) {
    const bool shade = rs.shade;
    const VolumeView &v = rs.volume;
    const int32_t n = rs.classifier.last + 1;
    for (int64_t k = run.begin; k < run.end; ++k) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        ++counters.samples;
        const int32_t label = label_of<T>(
            v.row_at<T>(nearest_index(p[1], v.dim[1]), nearest_index(p[2], v.dim[2]))[nearest_index(p[0], v.dim[0])], n);
        if (label >= 0 && composite_label<T>(rs, ray, p, label, acc, shade)) {
            *stop = k;
            return true;
        }
    }
    return false;
}

// indicator_trilinear for W lanes, each lane with its own label (as int32 and as float): the
// corners as sample_lanes reads them one at a time, compared, and blended in its order.
template <class L, class T>
HSO_INLINE typename L::F indicator_lanes(const VolumeView &v, typename L::F px, typename L::F py, typename L::F pz,
                                         typename L::I label, typename L::F label_f) {
    using F = typename L::F;
    constexpr int W = L::W;
    const AxisLanes<L> x = axis_lanes<L>(px, v.dim[0]);
    const AxisLanes<L> y = axis_lanes<L>(py, v.dim[1]);
    const AxisLanes<L> z = axis_lanes<L>(pz, v.dim[2]);
    constexpr bool kFloat = __is_same(T, float);
    alignas(64) int32_t value[kFloat ? 1 : 8][W];
    alignas(64) float fvalue[kFloat ? 8 : 1][W];
    if constexpr (kFloat) load_corners<L, T>(v, x, y, z, fvalue);
    else load_corners<L, T>(v, x, y, z, value);
    const F one = L::set(1.0f), zero = L::set(0.0f);
    const auto is = [&](int i) {
        if constexpr (kFloat) return select(!(L::load(fvalue[i]) != label_f), one, zero);
        else return select(L::loadi(value[i]) == label, one, zero);
    };
    const F a = lerp_lanes<L>(is(0), is(1), x.f);
    const F b = lerp_lanes<L>(is(2), is(3), x.f);
    const F c = lerp_lanes<L>(is(4), is(5), x.f);
    const F d = lerp_lanes<L>(is(6), is(7), x.f);
    return lerp_lanes<L>(lerp_lanes<L>(a, b, y.f), lerp_lanes<L>(c, d, y.f), z.f);
}

template <class L, class T>
HSO_INLINE bool integrate_labels_lanes(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                       WorkerCounters &counters, int64_t *stop) {
    const bool shade = rs.shade;  // tested once per W points with a visible one
    using F = typename L::F;
    constexpr int W = L::W;
    const VolumeView &v = rs.volume;
    const int32_t n = rs.classifier.last + 1;
    const F step = L::set(rs.step), half = L::set(0.5f);
    for (int64_t k = run.begin; k < run.end; k += W) {
        const int lanes = run.end - k < W ? int(run.end - k) : W;
        const F t = to_float(L::seti(int32_t(k)) + L::iota()) * step;  // lattice_position()
        F p[3];
        alignas(64) int32_t index[3][W];
        for (int a = 0; a < 3; ++a) {
            p[a] = L::set(ray.entry[a]) + L::set(ray.dir[a]) * t;
            const AxisLanes<L> axis = axis_lanes<L>(p[a], v.dim[a]);  // nearest_index()
            L::storei(index[a], axis.c0 + select(axis.f >= half, axis.step_up, L::seti(0)));
        }
        alignas(64) int32_t label[W];
        uint32_t live = 0;
        for (int j = lanes; j < W; ++j) label[j] = -1;  // past the run: never composited
        for (int j = 0; j < lanes; ++j) {
            label[j] = label_of<T>(v.row_at<T>(index[1][j], index[2][j])[index[0][j]], n);
            if (label[j] >= 0 && rs.classifier.rows[kTableRowFloats * uint32_t(label[j]) + 3] != 0.0f)
                live |= uint32_t(1) << j;
        }
        if (live) {
            // The rows of the visible lanes (others stay 0 and are not composited).
            alignas(64) float colour[4][W] = {};
            for (uint32_t m = live; m; m &= m - 1) {
                const int j = __builtin_ctz(m);
                const float *row = rs.classifier.rows + kTableRowFloats * uint32_t(label[j]);
                for (int c = 0; c < 4; ++c) colour[c][j] = row[c];
            }
            typename L::F rgb[3] = {L::load(colour[0]), L::load(colour[1]), L::load(colour[2])};
            if (shade) {  // composite_label's shading, on all lanes
                const typename L::I li = L::loadi(label);
                const F lf = to_float(li);
                F g[3];
                for (int a = 0; a < 3; ++a) {
                    F q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
                    q0[a] = q0[a] - L::set(1.0f);
                    q1[a] = q1[a] + L::set(1.0f);
                    g[a] = (indicator_lanes<L, T>(v, q1[0], q1[1], q1[2], li, lf) -
                            indicator_lanes<L, T>(v, q0[0], q0[1], q0[2], li, lf)) *
                           L::set(rs.gradient_scale[a]);
                }
                F k, specular;
                headlight_lanes<L>(RayView<L>(ray).v, g, &k, &specular);
                light_lanes<L>(k, specular, rgb);
            }
            const int j = composite_lanes<L>(rs, rgb, L::load(colour[3]), live, acc);
            if (j >= 0) {
                counters.samples += uint64_t(j + 1);
                *stop = k + j;
                return true;
            }
        }
        counters.samples += uint64_t(lanes);
    }
    return false;
}

// integrate_run() for label tables, shaded if rs.shade. Called through the kernel table
// (kernel.h), once per run.
template <class L, class T>
bool integrate_labels(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                      int64_t *stop) {
    if constexpr (L::W > 1) {
        if (run.end <= kMaxLaneIndex) return integrate_labels_lanes<L, T>(rs, ray, run, acc, counters, stop);
        // Longer rays borrow the scalar kernel's copy (the same bits), as integrate_extreme does.
        return scalar_integrator(IntegratorKind::Labels, voxel_kind_of<T>(), 0)(
            rs, ray, run, acc, counters, stop);
    } else {
        return integrate_labels_scalar<T>(rs, ray, run, acc, counters, stop);
    }
}

}  // namespace hso
