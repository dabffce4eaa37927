// What happens to the lattice points a traversal hands over (run.h): trilinear interpolation,
// post-interpolative classification, optional Blinn-Phong headlight shading, front-to-back
// compositing and early ray termination. The lane steps here (classify_lanes, shade_lanes,
// composite_lanes) serve every mode of the skeleton (integrate_skeleton.h); Points below is the
// mode of plain classification, and integrate_run() the table entry every traversal and the
// oracle use.
//
// Every function is one body over the lane type L: at L::W == 1 (scalar::Lanes) it is the
// scalar reference, at 8 and 16 lanes the SIMD levels, with the same operations in the same
// order, so every level produces the reference's bits.
#pragma once

#include <cstdint>

#include "base/counters.h"
#include "base/lanes_scalar.h"
#include "base/ray.h"
#include "base/run.h"
#include "base/volume.h"
#include "classify/classify.h"
#include "integrate/integrate_skeleton.h"
#include "integrate/sample_lanes.h"
#include "setup/kernel_types.h"
#include "setup/render_setup.h"

namespace hso {

// Headlight Blinn-Phong: the light sits at the eye, so the half vector is the view vector.
constexpr float kAmbient = 0.25f, kDiffuse = 0.75f, kSpecular = 0.3f;  // shininess 32
constexpr float kFlatGradient2 = 1e-12f;   // |gradient|^2 at or below this has no normal

// Front to back: colour += w * c, opacity += w (as w * 1, the same bits). True when the ray is
// terminated (its opacity reached rs.termination). One lane at a time: the chain is serial.
HSO_INLINE bool composite(const RenderSetup &rs, const float c[3], float alpha, RayAccum &acc) {
    const float w = (1.0f - acc.rgba[3]) * alpha;
    acc.rgba[0] += w * c[0];
    acc.rgba[1] += w * c[1];
    acc.rgba[2] += w * c[2];
    acc.rgba[3] += w;
    return acc.rgba[3] >= rs.termination;
}

// Classification of W lanes: colour and opacity, each lane as Classifier::classify.
template <class L>
struct ClassifiedLanes {
    typename L::F rgb[3], alpha;
};

// truncate() of lanes known to lie in [0, 2^31): one lane converts as C++ does, without the
// out-of-range case (INT32_MIN) it cannot reach.
template <class L>
HSO_INLINE typename L::I truncate_in_range(typename L::F u) {
    if constexpr (L::W == 1) {
        float x;
        L::store(&x, u);
        return L::seti(int32_t(x));
    } else {
        return truncate(u);
    }
}

// With Skip (along a ray), lanes whose rows are all transparent skip reading them: a dense run
// crosses long transparent stretches. The batches across rays do not test: there the test and
// its branch cost more than the rows they save (2-3% of a translucent frame).
template <class L, bool Skip = true>
HSO_INLINE ClassifiedLanes<L> classify_lanes(const Classifier &cl, typename L::F s) {
    using F = typename L::F;
    F u = (s - L::set(cl.lo)) * L::set(cl.scale);
    u = max(u, L::set(0.0f));
    u = min(u, L::set(cl.last_f));
    const typename L::I i = truncate_in_range<L>(u);
    const F f = u - to_float(i);
    ClassifiedLanes<L> out;
    // Every lane's opacity is zero: the rows need no transposing. (One lane reads its row anyway.)
    if (Skip && L::W > 1 && cl.rows_transparent(reduce_min(i), reduce_max(i))) {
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

// The light a gradient g gives W points, each seen along its own unit vector `view` (Ray::view):
// the factor k on the colour and the highlight. A flat field (|g|^2 <= kFlatGradient2) has no
// normal and is lit as if it faced the eye; every lane computes both and keeps its own.
template <class L>
HSO_INLINE void headlight_lanes(const typename L::F view[3], const typename L::F g[3], typename L::F *k,
                                typename L::F *specular) {
    using F = typename L::F;
    const F len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    const typename L::M shaped = len2 > L::set(kFlatGradient2);
    F ndotv = (g[0] * view[0] + g[1] * view[1] + g[2] * view[2]) / sqrt(len2);
    ndotv = select(ndotv < L::set(0.0f), negate(ndotv), ndotv);  // two-sided
    ndotv = select(ndotv > L::set(1.0f), L::set(1.0f), ndotv);
    F s = ndotv * ndotv;  // ^2
    s = s * s;            // ^4
    s = s * s;            // ^8
    s = s * s;            // ^16
    s = s * s;            // ^32
    *specular = select(shaped, L::set(kSpecular) * s, L::set(0.0f));
    *k = select(shaped, L::set(kAmbient) + L::set(kDiffuse) * ndotv, L::set(kAmbient + kDiffuse));
}

// Colour channels lit by headlight_lanes()' factor k and highlight: min(c * k + specular, 1).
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

// Shades the colours of the lanes in `live` at the points p, seen along `view`: the
// central-difference gradient (six trilinear samples), then the headlight.
template <class L, class T>
HSO_INLINE void shade_lanes(const RenderSetup &rs, const typename L::F view[3], const typename L::F p[3],
                            typename L::F rgb[3], uint32_t live = ~uint32_t(0)) {
    using F = typename L::F;
    F g[3];
    gradient_lanes<L, T>(rs.volume, rs.fetch, p, rs.gradient_scale, live, g);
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

// One point shaded by shade_lanes at W = 1: the scalar kernel's entry ShadePoint
// (kernel_types.h), which every level borrows for the lanes it shades one at a time.
template <class T>
void shade_point(const RenderSetup &rs, const float view[3], const float at[3], float rgb[3]) {
    using S = scalar::Lanes;
    const S::F p[3] = {S::load(&at[0]), S::load(&at[1]), S::load(&at[2])};
    const S::F v[3] = {S::load(&view[0]), S::load(&view[1]), S::load(&view[2])};
    S::F c[3] = {S::load(&rgb[0]), S::load(&rgb[1]), S::load(&rgb[2])};
    shade_lanes<S, T>(rs, v, p, c);
    for (int i = 0; i < 3; ++i) S::store(&rgb[i], c[i]);
}

// The lanes set in `live` shaded one at a time by the scalar kernel's shade_point: at[a][j] is
// lane j's point, view[a][j] its view, c[a][j] its colour. One copy per level for every voxel
// type, as the "one out-of-line copy of rare scalar fallbacks" asks: 10.7 KB less than
// a copy per level and type, for octree_opaque.avx2 1188.2 -> 1190.3 instructions per ray.
template <class L>
HSO_NOINLINE void shade_lane_by_lane(const RenderSetup &rs, const float (*view)[L::W], const float (*at)[L::W],
                                     uint32_t live, float (*c)[L::W]) {
    const ShadePoint shade = scalar_shade_point(rs.volume.kind);
    for (uint32_t m = live; m; m &= m - 1) {
        const int j = __builtin_ctz(m);
        const float p[3] = {at[0][j], at[1][j], at[2][j]}, v[3] = {view[0][j], view[1][j], view[2][j]};
        float rgb[3] = {c[0][j], c[1][j], c[2][j]};
        shade(rs, v, p, rgb);
        for (int i = 0; i < 3; ++i) c[i][j] = rgb[i];
    }
}

// shade_lanes() for the lanes set in `live` (the others' colours are left unspecified).
template <class L, class T>
HSO_INLINE void shade_live_lanes(const RenderSetup &rs, const typename L::F view[3], const typename L::F p[3],
                                 uint32_t live, typename L::F rgb[3]) {
    if (L::W == 1 || __builtin_popcount(live) > kLaneByLaneShading) return shade_lanes<L, T>(rs, view, p, rgb, live);
    alignas(64) float v[3][L::W], at[3][L::W], c[3][L::W];
    for (int a = 0; a < 3; ++a) {
        L::store(v[a], view[a]);
        L::store(at[a], p[a]);
        L::store(c[a], rgb[a]);
    }
    shade_lane_by_lane<L>(rs, v, at, live, c);
    for (int a = 0; a < 3; ++a) rgb[a] = L::load(c[a]);
}

// shade_live_lanes() out of line, for the integrators along one ray: one copy per voxel type
// serves the point and the segment integrators, called once per W points with a visible one.
// (The batch across rays keeps it inline: out of line there, octree_opaque.avx2 took 0.3% more
// instructions.)
template <class L, class T>
HSO_NOINLINE void shade_lanes_out_of_line(const RenderSetup &rs, const typename L::F view[3], const typename L::F p[3],
                                          uint32_t live, typename L::F rgb[3]) {
    shade_live_lanes<L, T>(rs, view, p, live, rgb);
}

// The shading of the integrators along one ray: out of line at the SIMD levels, inline in the
// scalar loop, which has the registers.
template <class L, class T>
HSO_INLINE void shade_along_ray(const RenderSetup &rs, const Ray &ray, const typename L::F p[3], uint32_t live,
                                typename L::F rgb[3]) {
    if constexpr (L::W == 1) shade_lanes<L, T>(rs, RayView<L>(ray).v, p, rgb);
    else shade_lanes_out_of_line<L, T>(rs, RayView<L>(ray).v, p, live, rgb);
}

// Composites the lanes set in `live` (not 0) one after the other, in lane order. Returns the lane
// whose composite terminated the ray, or -1.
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
        const int j = W == 1 ? 0 : __builtin_ctz(live);
        live &= live - 1;
        const float c[3] = {r[j], g[j], b[j]};
        if (composite(rs, c, alpha[j], acc)) return j;
    } while (W > 1 && live);
    return -1;
}

// The mode of plain classification (integrate_skeleton.h): each point sampled, classified,
// shaded if Shade, composited. (Classifying a 64-point chunk before compositing any of it, to
// keep data-dependent branches away from the loads, measured 15% slower here.)
template <class L, class T, bool Shade>
struct Points {
    static constexpr IntegratorKind kKind = IntegratorKind::Points;
    static constexpr int kStopOffset = 0;
    using F = typename L::F;
    const RenderSetup &rs;
    const Ray &ray;
    RayAccum &acc;
    ClassifiedLanes<L> cl;

    HSO_INLINE Points(const RenderSetup &s, const Ray &r, RayAccum &a) : rs(s), ray(r), acc(a) {}
    HSO_INLINE bool start(Run run, int64_t *first, int64_t *end) const {
        *first = run.begin;
        *end = run.end;
        return true;
    }
    HSO_INLINE uint32_t classify(int64_t, const F p[3], uint32_t in) {
        cl = classify_lanes<L>(rs.classifier, sample_lanes<L, T>(rs.volume, rs.fetch, p[0], p[1], p[2]));
        return bits(cl.alpha != L::set(0.0f)) & in;  // zero opacity contributes exactly nothing
    }
    HSO_INLINE void shade(const F p[3], uint32_t live) {
        if (Shade) shade_along_ray<L, T>(rs, ray, p, live, cl.rgb);
    }
    HSO_INLINE int composite(uint32_t live) { return composite_lanes<L>(rs, cl.rgb, cl.alpha, live, acc); }
    HSO_INLINE void finish(int64_t) const {}
};

// The scalar reference for one point p (the oracle's dense walk): the skeleton's step at W = 1.
// Counts the sample; true when the ray is terminated.
template <class T>
HSO_INLINE bool integrate_sample(const RenderSetup &rs, const Ray &ray, const float p[3], RayAccum &acc,
                                 WorkerCounters &counters, bool shade) {
    using S = scalar::Lanes;
    ++counters.samples;
    const S::F q[3] = {S::set(p[0]), S::set(p[1]), S::set(p[2])};
    return shade ? integrate_step<S>(Points<S, T, true>(rs, ray, acc), 0, q, 1) >= 0
                 : integrate_step<S>(Points<S, T, false>(rs, ray, acc), 0, q, 1) >= 0;
}

// Samples and composites the points of `run` in order, shaded if rs.shade. Returns true when the
// ray is terminated, with *stop = the terminating point. Called through the kernel table
// (kernel.h), once per run.
//
// One table entry for both shadings, but two loops, not one testing a flag: any shading code in
// the unshaded loop, inline or a call, costs that loop registers (instruction_budget, per
// composited sample: none.avx2 +4.2% inline, +2.5% as a call; none.scalar +3.5%), and that loop
// is `none`'s and the distance map's. The shaded loop calls its shading out of line
// (shade_lanes_out_of_line), so both stay small.
template <class L, class T>
bool integrate_run(const RenderSetup &rs, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                   int64_t *stop) {
    return rs.shade ? integrate_or_borrow<L, Points<L, T, true>>(rs, ray, run, acc, counters, stop)
                    : integrate_or_borrow<L, Points<L, T, false>>(rs, ray, run, acc, counters, stop);
}

}  // namespace hso
