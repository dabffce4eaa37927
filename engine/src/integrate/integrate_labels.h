// The label-map integrator (hso_transfer_function_desc.labels, hso.h LABEL MAPS): what
// integrate.h does for scalars, for a volume of integer labels. Each lattice point takes the value
// of its nearest voxel (never a blend of labels), which selects one baked table row as it is, or
// nothing when the value is no label of the table; shading lights the point by the gradient of
// its own label's indicator field [voxel == label], so the boundary between any two labels is
// lit. A mode of its own (integrate_skeleton.h), so the plain compositing loop stays as it is.
//
// One copy per level serves every voxel type: the type is read where a voxel is (the nearest
// voxel's label, the corners of the indicator blends; rs.volume.kind, the same for a whole
// render), so the mode's loop, shading and compositing are compiled once, not four times, in
// every kernel (issue 26 item 5).
//
// Every level, the scalar reference at W = 1 included, computes the lattice positions, the
// nearest voxel's index and the shading (indicator blends, gradient, headlight) on its lanes
// with the same float operations in the same order, looks the labels up lane by lane and
// composites the visible lanes one after the other, so every level gives the reference's bits
// and counts exactly its samples.
#pragma once

#include <cstdint>

#include "integrate/integrate.h"
#include "setup/kernel_types.h"

namespace hso {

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

// The labels of W lanes' nearest voxels (index[axis][lane]), -1 where a lane is not in `in` or
// its voxel is no label of the n-entry table.
template <class L, class T>
HSO_INLINE void load_labels(const VolumeView &v, const int32_t (*index)[L::W], uint32_t in, int32_t n,
                            int32_t *label) {
#pragma GCC unroll 1  // a loop, not W loads in each of four copies
    for (int j = 0; j < L::W; ++j)
        label[j] = in >> j & 1 ? label_of<T>(v.row_at<T>(index[1][j], index[2][j])[index[0][j]], n) : -1;
}

// The trilinear blend of the indicator field [voxel == label] (volume.h, blend_trilinear) at W
// points, each lane with its own label (as int32 and as float): the corners as sample_lanes
// reads them one at a time, compared (integers as int32, float voxels as they are: NaN equals no
// label), and blended in its order.
template <class L>
HSO_INLINE typename L::F indicator_lanes(const VolumeView &v, typename L::F px, typename L::F py, typename L::F pz,
                                         typename L::I label, typename L::F label_f) {
    using F = typename L::F;
    constexpr int W = L::W;
    const AxisLanes<L> x = axis_lanes<L>(px, v.dim[0]);
    const AxisLanes<L> y = axis_lanes<L>(py, v.dim[1]);
    const AxisLanes<L> z = axis_lanes<L>(pz, v.dim[2]);
    const F one = L::set(1.0f), zero = L::set(0.0f);
    F in[8];
    if (v.kind == VoxelKind::Float32) {
        alignas(64) float value[8][W];
        load_corners<L, float>(v, x, y, z, value);
        for (int i = 0; i < 8; ++i) in[i] = select(!(L::load(value[i]) != label_f), one, zero);
    } else {
        alignas(64) int32_t value[8][W];
        switch (v.kind) {
            case VoxelKind::Uint8: load_corners<L, uint8_t>(v, x, y, z, value); break;
            case VoxelKind::Uint16: load_corners<L, uint16_t>(v, x, y, z, value); break;
            default: load_corners<L, int16_t>(v, x, y, z, value); break;
        }
        for (int i = 0; i < 8; ++i) in[i] = select(L::loadi(value[i]) == label, one, zero);
    }
    const F a = lerp_lanes<L>(in[0], in[1], x.f);
    const F b = lerp_lanes<L>(in[2], in[3], x.f);
    const F c = lerp_lanes<L>(in[4], in[5], x.f);
    const F d = lerp_lanes<L>(in[6], in[7], x.f);
    return lerp_lanes<L>(lerp_lanes<L>(a, b, y.f), lerp_lanes<L>(c, d, y.f), z.f);
}

// The mode of label tables (integrate_skeleton.h): the lattice positions, the nearest voxel's
// index (round half up, clamped: one of the two filter_axis voxels) and the shading on W lanes,
// the labels looked up lane by lane.
template <class L>
struct Labels {
    static constexpr IntegratorKind kKind = IntegratorKind::Labels;
    static constexpr int kStopOffset = 0;
    static constexpr int W = L::W;
    using F = typename L::F;
    const RenderSetup &rs;
    const Ray &ray;
    RayAccum &acc;
    alignas(64) int32_t label[W];
    F rgb[3], alpha;

    HSO_INLINE Labels(const RenderSetup &s, const Ray &r, RayAccum &a) : rs(s), ray(r), acc(a) {}
    HSO_INLINE bool start(Run run, int64_t *first, int64_t *end) const {
        *first = run.begin;
        *end = run.end;
        return true;
    }

    HSO_INLINE uint32_t classify(int64_t, const F p[3], uint32_t in) {
        const VolumeView &v = rs.volume;
        const int32_t n = rs.classifier.last + 1;
        alignas(64) int32_t index[3][W];
        for (int a = 0; a < 3; ++a) {
            const AxisLanes<L> axis = axis_lanes<L>(p[a], v.dim[a]);
            L::storei(index[a], axis.c0 + select(axis.f >= L::set(0.5f), axis.step_up, L::seti(0)));
        }
        // Past the run, or no label: -1, never composited.
        switch (v.kind) {
            case VoxelKind::Uint8: load_labels<L, uint8_t>(v, index, in, n, label); break;
            case VoxelKind::Uint16: load_labels<L, uint16_t>(v, index, in, n, label); break;
            case VoxelKind::Int16: load_labels<L, int16_t>(v, index, in, n, label); break;
            default: load_labels<L, float>(v, index, in, n, label); break;
        }
        uint32_t live = 0;
        for (int j = 0; j < W; ++j)
            if (label[j] >= 0 && rs.classifier.rows[kTableRowFloats * uint32_t(label[j]) + 3] != 0.0f)
                live |= uint32_t(1) << j;
        if (live == 0) return 0;
        // The rows of the visible lanes (others stay 0 and are not composited).
        alignas(64) float colour[4][W] = {};
        for (uint32_t m = live; m; m &= m - 1) {
            const int j = __builtin_ctz(m);
            const float *row = rs.classifier.rows + kTableRowFloats * uint32_t(label[j]);
            for (int c = 0; c < 4; ++c) colour[c][j] = row[c];
        }
        for (int c = 0; c < 3; ++c) rgb[c] = L::load(colour[c]);
        alpha = L::load(colour[3]);
        return live;
    }

    // Each point lit by the gradient of its own label's indicator field.
    HSO_INLINE void shade(const F p[3], uint32_t) {
        if (!rs.shade) return;
        const typename L::I li = L::loadi(label);
        const F lf = to_float(li);
        F g[3];
        for (int a = 0; a < 3; ++a) {
            F q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
            q0[a] = q0[a] - L::set(1.0f);
            q1[a] = q1[a] + L::set(1.0f);
            g[a] = (indicator_lanes<L>(rs.volume, q1[0], q1[1], q1[2], li, lf) -
                    indicator_lanes<L>(rs.volume, q0[0], q0[1], q0[2], li, lf)) *
                   L::set(rs.gradient_scale[a]);
        }
        F k, specular;
        headlight_lanes<L>(RayView<L>(ray).v, g, &k, &specular);
        light_lanes<L>(k, specular, rgb);
    }

    HSO_INLINE int composite(uint32_t live) { return composite_lanes<L>(rs, rgb, alpha, live, acc); }
    HSO_INLINE void finish(int64_t) const {}
};

// integrate_run() for label tables, any voxel type, shaded if rs.shade. Called through the
// kernel table (kernel.h), once per run.
template <class L>
bool integrate_labels(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                      int64_t *stop) {
    return integrate_or_borrow<L, Labels<L>>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
