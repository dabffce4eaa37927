// What happens to the lattice points a traversal hands over (run.h): trilinear interpolation,
// post-interpolative classification, optional Blinn-Phong headlight shading, front-to-back
// compositing and early ray termination. integrate_run() is the one integrator every traversal
// and the oracle use; it takes L::W points at a time and composites them in ray order.
//
// L::W == 1 is the scalar reference: integrate_sample() below, one point at a time. The SIMD
// levels (L::W = 8, 16) do the same operations on W lanes (sample_lanes.h and below) and then
// composite the lanes one after the other, so every level produces the reference's bits and
// counts exactly its samples: a lane past the terminating point is computed but never counted.
#pragma once

#include <cstdint>

#include "base/counters.h"
#include "base/ray.h"
#include "base/run.h"
#include "base/volume.h"
#include "classify/classify.h"
#include "integrate/sample_lanes.h"
#include "setup/kernel_types.h"
#include "setup/render_setup.h"

namespace hso {

// Headlight Blinn-Phong: the light sits at the eye, so the half vector is the view vector.
constexpr float kAmbient = 0.25f, kDiffuse = 0.75f, kSpecular = 0.3f;  // shininess 32
constexpr float kFlatGradient2 = 1e-12f;   // |gradient|^2 at or below this has no normal

// The light a gradient g gives a point seen along the unit vector `view` (Ray::view): the factor
// on the colour, and the highlight in *specular.
HSO_INLINE float headlight(const float view[3], const float g[3], float *specular) {
    const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (!(len2 > kFlatGradient2)) {  // flat field: no normal, light it as if it faced the eye
        *specular = 0.0f;
        return kAmbient + kDiffuse;
    }
    float ndotv = (g[0] * view[0] + g[1] * view[1] + g[2] * view[2]) / __builtin_sqrtf(len2);
    ndotv = ndotv < 0.0f ? -ndotv : ndotv;  // two-sided
    ndotv = ndotv > 1.0f ? 1.0f : ndotv;
    float s = ndotv * ndotv;                // ^2
    s *= s;                                 // ^4
    s *= s;                                 // ^8
    s *= s;                                 // ^16
    s *= s;                                 // ^32
    *specular = kSpecular * s;
    return kAmbient + kDiffuse * ndotv;
}

// A colour channel lit by headlight()'s factor k and highlight: min(c * k + specular, 1).
HSO_INLINE float lit(float c, float k, float specular) {
    const float v = c * k + specular;
    return v < 1.0f ? v : 1.0f;
}

template <class T>
HSO_INLINE float shade_factor_and_specular(const RenderSetup &rs, const float view[3], const float p[3],
                                           float *specular) {
    float g[3];
    for (int a = 0; a < 3; ++a) {
        float q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
        q0[a] -= 1.0f;
        q1[a] += 1.0f;
        g[a] = (sample_trilinear<T>(rs.volume, q1) - sample_trilinear<T>(rs.volume, q0)) *
               rs.gradient_scale[a];
    }
    return headlight(view, g, specular);
}

// Front to back: colour += w * c, opacity += w (as w * 1, the same bits). True when the ray is
// terminated (its opacity reached rs.termination).
HSO_INLINE bool composite(const RenderSetup &rs, const float c[3], float alpha, RayAccum &acc) {
    const float w = (1.0f - acc.rgba[3]) * alpha;
    acc.rgba[0] += w * c[0];
    acc.rgba[1] += w * c[1];
    acc.rgba[2] += w * c[2];
    acc.rgba[3] += w;
    return acc.rgba[3] >= rs.termination;
}

// The scalar reference: samples the point p and composites it, shaded if `shade`. Returns true
// when the ray is terminated.
template <class T>
HSO_INLINE bool integrate_sample(const RenderSetup &rs, const Ray &ray, const float p[3], RayAccum &acc,
                                 WorkerCounters &counters, bool shade) {
    ++counters.samples;
    float c[4];
    rs.classifier.classify(sample_trilinear<T>(rs.volume, p), c);
    const float alpha = c[3];
    if (alpha == 0.0f) return false;  // contributes exactly nothing; skipped space is all this
    if (shade) {
        float specular;
        const float k = shade_factor_and_specular<T>(rs, ray.view, p, &specular);
        for (int i = 0; i < 3; ++i) c[i] = lit(c[i], k, specular);
    }
    return composite(rs, c, alpha, acc);
}

// Classification of W lanes: colour and opacity, each lane as Classifier::classify.
template <class L>
struct ClassifiedLanes {
    typename L::F rgb[3], alpha;
};

template <class L>
HSO_INLINE ClassifiedLanes<L> classify_lanes(const Classifier &cl, typename L::F s) {
    using F = typename L::F;
    F u = (s - L::set(cl.lo)) * L::set(cl.scale);
    u = max(u, L::set(0.0f));
    u = min(u, L::set(cl.last_f));
    const typename L::I i = truncate(u);
    const F f = u - to_float(i);
    ClassifiedLanes<L> out;
    if (cl.rows_transparent(reduce_min(i), reduce_max(i))) {  // every lane's opacity is zero
        out.alpha = L::set(0.0f);
        return out;
    }
    alignas(64) int32_t index[L::W];
    L::storei(index, i);
    F row[kTableRowFloats];
    L::load_rows(cl.rows, index, row);
    for (int c = 0; c < 3; ++c) out.rgb[c] = row[c] + f * row[4 + c];
    out.alpha = row[3] + f * row[7];
    return out;
}

// headlight() for W lanes, each seen along its own view: the factor on the colour and the
// highlight. Every lane computes both branches and keeps the one its scalar twin takes.
template <class L>
HSO_INLINE void headlight_lanes(const typename L::F view[3], const typename L::F g[3], typename L::F *k,
                                typename L::F *specular) {
    using F = typename L::F;
    const F len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    const typename L::M shaped = len2 > L::set(kFlatGradient2);
    F ndotv = (g[0] * view[0] + g[1] * view[1] + g[2] * view[2]) / sqrt(len2);
    ndotv = select(ndotv < L::set(0.0f), negate(ndotv), ndotv);
    ndotv = select(ndotv > L::set(1.0f), L::set(1.0f), ndotv);
    F s = ndotv * ndotv;
    s = s * s;
    s = s * s;
    s = s * s;
    s = s * s;
    *specular = select(shaped, L::set(kSpecular) * s, L::set(0.0f));
    *k = select(shaped, L::set(kAmbient) + L::set(kDiffuse) * ndotv, L::set(kAmbient + kDiffuse));
}

// lit() for W lanes.
template <class L>
HSO_INLINE void light_lanes(typename L::F k, typename L::F specular, typename L::F rgb[3]) {
    for (int i = 0; i < 3; ++i) {
        const typename L::F v = rgb[i] * k + specular;
        rgb[i] = select(v < L::set(1.0f), v, L::set(1.0f));
    }
}

// The view of a ray in every lane (the integrators along one ray).
template <class L>
struct RayView {
    typename L::F v[3];
    HSO_INLINE explicit RayView(const Ray &ray) : v{L::set(ray.view[0]), L::set(ray.view[1]), L::set(ray.view[2])} {}
};

// Shades W lanes' colours at the points p, seen along `view`, as integrate_sample() does one.
template <class L, class T>
HSO_INLINE void shade_lanes(const RenderSetup &rs, const typename L::F view[3], const typename L::F p[3],
                            typename L::F rgb[3]) {
    using F = typename L::F;
    F g[3];
    for (int a = 0; a < 3; ++a) {
        F q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
        q0[a] = q0[a] - L::set(1.0f);
        q1[a] = q1[a] + L::set(1.0f);
        g[a] = (sample_lanes<L, T>(rs.volume, rs.fetch, q1[0], q1[1], q1[2]) -
                sample_lanes<L, T>(rs.volume, rs.fetch, q0[0], q0[1], q0[2])) *
               L::set(rs.gradient_scale[a]);
    }
    F k, specular;
    headlight_lanes<L>(view, g, &k, &specular);
    light_lanes<L>(k, specular, rgb);
}

// Shading W lanes costs six W-lane trilinear samples however few lanes are visible, and a thin
// surface often leaves one visible lane in a batch: it is shaded by the scalar reference instead
// (six scalar samples; the same bits). With the voxel pairs gathered, two lanes already shade
// cheaper as lanes (2.8% fewer instructions on engine's opaque preset at AVX2 than with two
// lane by lane; the same time at AVX-512).
constexpr int kLaneByLaneShading = 1;

// The lanes set in `live` shaded one at a time: at[a][j] is lane j's point, view[a][j] its view,
// c[a][j] its colour.
template <class L, class T>
HSO_NOINLINE void shade_lane_by_lane(const RenderSetup &rs, const float (*view)[L::W], const float (*at)[L::W],
                                     uint32_t live, float (*c)[L::W]) {
    for (uint32_t m = live; m; m &= m - 1) {
        const int j = __builtin_ctz(m);
        const float p[3] = {at[0][j], at[1][j], at[2][j]}, v[3] = {view[0][j], view[1][j], view[2][j]};
        float specular;
        const float k = shade_factor_and_specular<T>(rs, v, p, &specular);
        for (int i = 0; i < 3; ++i) c[i][j] = lit(c[i][j], k, specular);
    }
}

// shade_lanes() for the lanes set in `live` (the others' colours are left unspecified).
template <class L, class T>
HSO_INLINE void shade_live_lanes(const RenderSetup &rs, const typename L::F view[3], const typename L::F p[3],
                                 uint32_t live, typename L::F rgb[3]) {
    if (__builtin_popcount(live) > kLaneByLaneShading) return shade_lanes<L, T>(rs, view, p, rgb);
    alignas(64) float v[3][L::W], at[3][L::W], c[3][L::W];
    for (int a = 0; a < 3; ++a) {
        L::store(v[a], view[a]);
        L::store(at[a], p[a]);
        L::store(c[a], rgb[a]);
    }
    shade_lane_by_lane<L, T>(rs, v, at, live, c);
    for (int a = 0; a < 3; ++a) rgb[a] = L::load(c[a]);
}

// shade_live_lanes() out of line, for the integrators along one ray: one copy per voxel type
// serves the point and the segment integrators, called once per W points with a visible one.
template <class L, class T>
HSO_NOINLINE void shade_ray_lanes(const RenderSetup &rs, const Ray &ray, const typename L::F p[3], uint32_t live,
                                  typename L::F rgb[3]) {
    shade_live_lanes<L, T>(rs, RayView<L>(ray).v, p, live, rgb);
}

// Composites the lanes set in `live` one after the other, in lane order. Returns the lane whose
// composite terminated the ray, or -1.
template <class L>
HSO_INLINE int composite_lanes(const RenderSetup &rs, const typename L::F rgb[3], typename L::F opacity,
                               uint32_t live, RayAccum &acc) {
    constexpr int W = L::W;
    alignas(64) float r[W], g[W], b[W], alpha[W];
    L::store(r, rgb[0]);
    L::store(g, rgb[1]);
    L::store(b, rgb[2]);
    L::store(alpha, opacity);
    do {
        const int j = __builtin_ctz(live);
        live &= live - 1;
        const float c[3] = {r[j], g[j], b[j]};
        if (composite(rs, c, alpha[j], acc)) return j;
    } while (live);
    return -1;
}

// Lattice indices of one run must fit the lanes' int32 arithmetic; longer rays (possible only
// with extreme anisotropy and tiny steps) take the scalar reference for that run.
constexpr int64_t kMaxLaneIndex = int64_t(1) << 30;

// W points at a time: sample and classify all lanes, then composite the visible ones in ray
// order. (Classifying a 64-point chunk before compositing any of it, to keep data-dependent
// branches away from the loads, measured 15% slower here.)
template <class L, class T, bool Shade>
HSO_INLINE bool integrate_lanes(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                WorkerCounters &counters, int64_t *stop) {
    using F = typename L::F;
    constexpr int W = L::W;
    const F step = L::set(rs.step);
    for (int64_t k = run.begin; k < run.end; k += W) {
        const int lanes = run.end - k < W ? int(run.end - k) : W;
        // lattice_position(): t = float(k) * step, p = entry + dir * t.
        const F t = to_float(L::seti(int32_t(k)) + L::iota()) * step;
        F p[3];
        for (int a = 0; a < 3; ++a) p[a] = L::set(ray.entry[a]) + L::set(ray.dir[a]) * t;
        ClassifiedLanes<L> cl =
            classify_lanes<L>(rs.classifier, sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]));
        uint32_t live = bits(cl.alpha != L::set(0.0f)) & ((uint32_t(2) << (lanes - 1)) - 1);
        if (live == 0) {  // all zero opacity: nothing to composite
            counters.samples += uint64_t(lanes);
            continue;
        }
        if (Shade) shade_ray_lanes<L, T>(rs, ray, p, live, cl.rgb);
        const int j = composite_lanes<L>(rs, cl.rgb, cl.alpha, live, acc);
        if (j >= 0) {
            counters.samples += uint64_t(j + 1);
            *stop = k + j;
            return true;
        }
        counters.samples += uint64_t(lanes);
    }
    return false;
}

// The scalar reference's loop over the points of a run.
template <class T, bool Shade>
HSO_INLINE bool integrate_points(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                 WorkerCounters &counters, int64_t *stop) {
    for (int64_t k = run.begin; k < run.end; ++k) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        if (integrate_sample<T>(rs, ray, p, acc, counters, Shade)) {
            *stop = k;
            return true;
        }
    }
    return false;
}

// Samples and composites the points of `run` in order, shaded if rs.shade. Returns true when the
// ray is terminated, with *stop = the terminating point. Called through the kernel table
// (kernel.h), once per run.
template <class L, class T, bool Shade>
HSO_INLINE bool integrate_along(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc,
                                WorkerCounters &counters, int64_t *stop) {
    if constexpr (L::W > 1) return integrate_lanes<L, T, Shade>(rs, ray, run, acc, counters, stop);
    else return integrate_points<T, Shade>(rs, ray, run, acc, counters, stop);
}

// One table entry for both shadings, but two loops, not one testing a flag: any shading code in
// the unshaded loop, inline or a call, costs that loop registers (instruction_budget, per
// composited sample: none.avx2 +4.2% inline, +2.5% as a call; none.scalar +3.5%), and that loop
// is `none`'s and the distance map's. The shaded loop calls its shading out of line
// (shade_ray_lanes), so both stay small.
template <class L, class T>
bool integrate_run(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                   int64_t *stop) {
    if constexpr (L::W > 1) {
        // Longer rays are rare enough to borrow the scalar kernel's copy (the same bits) rather
        // than carry one more in every SIMD kernel.
        if (run.end > kMaxLaneIndex)
            return scalar_integrator(IntegratorKind::Points, voxel_kind_of<T>(), 0)(rs, ray, run, acc, counters, stop);
    }
    return rs.shade ? integrate_along<L, T, true>(rs, ray, run, acc, counters, stop)
                    : integrate_along<L, T, false>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
