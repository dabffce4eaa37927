// Turning "this octant (or ball) is empty" into a whole number of lattice points to skip.
//
// A leap at lattice point k over an empty region skips k itself and the next m points, where m
// is the largest count whose exact displacement m * step * |dir| stays at least `margin` inside
// the region. `margin` exceeds twice the worst rounding error of lattice_position() at this
// volume's size, so the float positions the sampler would compute for the skipped points lie
// inside the region too: skipping changes nothing in the image. A leap always advances at least
// one point (k itself is in the empty region), so every loop ends.
#pragma once

#include <cstdint>
#include <type_traits>

#include "base/lanes_scalar.h"
#include "base/octree_index.h"
#include "base/ray.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hso {

// Per axis, padded to 4 lanes for SSE (the fourth lane never limits a leap: never[3] = +inf).
struct alignas(16) LeapRay {
    float inv_abs_dir[4];   // 1 / |dir[a]|; 0 where dir[a] == 0
    float never[4];         // +inf where dir[a] == 0 (the ray never leaves along a), else 0
    float sign[4];          // +1 if dir[a] > 0 (it leaves a box through the upper face), else -1
    int32_t upper[4];       // 1 if dir[a] > 0, else 0
    float inv_max_abs;      // 1 / max |dir[a]|  (a cube of half-width D holds D / max|dir| of t)
    float inv_length;       // 1 / |dir|         (a ball of radius R holds R / |dir| of t)
    float inv_step;
};

// 1 / |dir|: how far in t a ball of radius 1 reaches (the distance map's leaps).
HSO_INLINE float inverse_length(const Ray &r) {
    float len2 = 0.0f;
    for (int a = 0; a < 3; ++a) len2 += r.dir[a] * r.dir[a];
    return 1.0f / __builtin_sqrtf(len2);
}

HSO_INLINE LeapRay make_leap_ray(const Ray &r, float step) {
    LeapRay l;
    float max_abs = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const float d = r.dir[a];
        const float ad = __builtin_fabsf(d);
        l.inv_abs_dir[a] = d == 0.0f ? 0.0f : 1.0f / ad;
        l.never[a] = d == 0.0f ? __builtin_inff() : 0.0f;
        l.sign[a] = d > 0.0f ? 1.0f : -1.0f;
        l.upper[a] = d > 0.0f ? 1 : 0;
        max_abs = ad > max_abs ? ad : max_abs;
    }
    l.inv_abs_dir[3] = 0.0f;
    l.never[3] = __builtin_inff();
    l.sign[3] = 1.0f;
    l.upper[3] = 0;
    // A ray that reaches a traversal has a non-zero direction (camera validation).
    l.inv_max_abs = 1.0f / max_abs;
    l.inv_length = inverse_length(r);
    l.inv_step = 1.0f / step;
    return l;
}

// The margin for a volume whose longest axis is `longest` voxels: |error of lattice_position|
// <= (|entry| + |dir * t|) * 2^-22 per axis, both terms below longest + 1, and two positions
// differ from their exact difference by at most twice that. leap_margin_test checks it.
HSO_INLINE float leap_margin(uint32_t longest) { return float(longest + 2) * 0x1p-19f; }

// 1 - 2^-20: shortens a leap's point count to absorb the rounding of the products that give it
// (leap_points).
constexpr float kLeapShrink = 0.99999905f;

// Where an octant face outside the volume moves to when a ray's reach is measured (exact_reach):
// beyond anything a ray can travel, so the volume's own boundary decides.
constexpr float kFarFace = 1e9f;

// The distance templates' unit: tenths of a cell (build/octree_build.h, template_distance).
constexpr float kTemplateUnit = 0.1f;

// The bodies below are lane bodies (issue 26: the scalar reference is the lane body at W = 1):
// the SIMD traversals run them on W rays at once, the scalar traversal on scalar::Lanes
// (base/lanes_scalar.h), so both do the same float operations in the same order by
// construction.

// Lattice points to advance, given the distance `t` (in reference voxels, already shortened by
// the margin, possibly +inf) that the ray may travel from point k without leaving the region.
// Always >= 1 and never past the end of the lattice. C is L::I in the SIMD lanes (rays of at
// most kMaxLaneRay points) and scalar::sl in the scalar traversal (64-bit lattice indices).
template <class L, class C>
HSO_INLINE C leap_points(typename L::F t, typename L::F inv_step, C k, C count) {
    using F = typename L::F;
    const C remaining = count - k;
    const F m = t * inv_step * L::set(kLeapShrink);
    C whole, one;  // m toward zero, in the count's width
    if constexpr (std::is_same_v<C, typename L::I>) {
        whole = truncate(m);
        one = L::seti(1);
    } else {
        whole = truncate_wide(m);
        one = C{1};
    }
    // (m is never NaN by construction; a NaN would still leap one point.)
    return select(m >= L::set(0.0f), select(m < to_float(remaining), whole + one, remaining), one);
}

HSO_INLINE int64_t leap_points(const LeapRay &l, float t, int64_t k, int64_t count) {
    using namespace scalar;
    return leap_points<Lanes>(sf{t}, sf{l.inv_step}, sl{k}, sl{count}).v;
}

// A ray's per-axis leap geometry as a lane body reads it: lane data of axis a at
// field + a * stride (the SIMD traversals' [3][lanes] arrays, or LeapRay's own fields).
struct LeapAxes {
    const float *inv_abs_dir, *never, *sign;
    const int32_t *upper;
    int stride;
};

HSO_INLINE LeapAxes leap_axes(const LeapRay &l) { return LeapAxes{l.inv_abs_dir, l.never, l.sign, l.upper, 1}; }

#if defined(__SSE2__)
// The three axes of one ray in SSE lanes (the fourth idle): what axis_exit needs of a lane type,
// for the scalar traversal (baseline x86-64 has SSE2).
namespace axes {
struct F { __m128 v; };
struct I { __m128i v; };
struct M { __m128 m; };
struct Lanes {
    using F = axes::F;
    using I = axes::I;
    using M = axes::M;
    static HSO_INLINE F set(float x) { return {_mm_set1_ps(x)}; }
    static HSO_INLINE I seti(int32_t x) { return {_mm_set1_epi32(x)}; }
};
HSO_INLINE F operator+(F a, F b) { return {_mm_add_ps(a.v, b.v)}; }
HSO_INLINE F operator-(F a, F b) { return {_mm_sub_ps(a.v, b.v)}; }
HSO_INLINE F operator*(F a, F b) { return {_mm_mul_ps(a.v, b.v)}; }
HSO_INLINE F max(F a, F b) { return {_mm_max_ps(a.v, b.v)}; }
HSO_INLINE M operator<(I a, I b) { return {_mm_castsi128_ps(_mm_cmplt_epi32(a.v, b.v))}; }
HSO_INLINE M operator>(I a, I b) { return {_mm_castsi128_ps(_mm_cmpgt_epi32(a.v, b.v))}; }
HSO_INLINE F select(M m, F a, F b) { return {_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v))}; }
HSO_INLINE F to_float(I a) { return {_mm_cvtepi32_ps(a.v)}; }
}  // namespace axes
#endif

// How far (reference voxels, margin deducted) the ray may travel from p before it leaves the
// octant box, on one axis: the face it leaves through is the upper one where it moves up
// (face = first + width * upper, the caller's integers). A face on the volume's side is no
// boundary (every position beyond it still maps to this octant's cells: cell_of clamps), so it
// moves to "far". An axis the ray does not move along gives +inf:
//   at   = face <= 0 ? -far : (face >= dim ? far : float(face))
//   gap  = (at - p) * sign - margin
//   t_a  = max(gap, 0) * inv_abs_dir + never.
// The reach is the minimum over the axes: exact_reach for the SIMD traversals' rays in lanes;
// the scalar traversal runs the same body with the three axes in SSE lanes (traverse_octree.h),
// and the minimum of values that are never NaN or -0 does not depend on the order.
template <class L>
HSO_INLINE typename L::F axis_exit(typename L::I face, typename L::I dim_minus_one, typename L::F p,
                                   typename L::F sign, typename L::F margin, typename L::F inv_abs_dir,
                                   typename L::F never) {
    using F = typename L::F;
    using M = typename L::M;
    const M low = face < L::seti(1), high = face > dim_minus_one;
    const F at = select(low, L::set(-kFarFace), select(high, L::set(kFarFace), to_float(face)));
    const F gap = (at - p) * sign - margin;
    return max(gap, L::set(0.0f)) * inv_abs_dir + never;
}

template <class L>
HSO_INLINE typename L::F exact_reach(const LeapAxes &g, const int32_t dim[3], float margin, const typename L::F p[3],
                                     const typename L::I first[3], typename L::I width) {
    typename L::F t = L::set(__builtin_inff());
    for (int a = 0; a < 3; ++a) {
        const int o = a * g.stride;
        const typename L::I face = first[a] + width * L::loadi(g.upper + o);
        t = min(axis_exit<L>(face, L::seti(dim[a] - 1), p[a], L::load(g.sign + o), L::set(margin),
                             L::load(g.inv_abs_dir + o), L::load(g.never + o)),
                t);
    }
    return t;
}

// The paper's template reach: the chamfer distances d[a] (template units) from the cell to the
// octant's boundary along each axis; a cube of half-width min d around p lies in the octant.
template <class L>
HSO_INLINE typename L::F template_reach(const typename L::I d[3], float margin, typename L::F inv_max_abs) {
    using F = typename L::F;
    const F reach = to_float(min(d[2], min(d[1], d[0]))) * L::set(kTemplateUnit) - L::set(margin);
    return select(reach > L::set(0.0f), reach * inv_max_abs, L::set(0.0f));
}

}  // namespace hso
