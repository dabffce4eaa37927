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

#include "base/octree_index.h"
#include "base/ray.h"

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

HSO_INLINE LeapRay make_leap_ray(const Ray &r, float step) {
    LeapRay l;
    float max_abs = 0.0f, len2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const float d = r.dir[a];
        const float ad = __builtin_fabsf(d);
        l.inv_abs_dir[a] = d == 0.0f ? 0.0f : 1.0f / ad;
        l.never[a] = d == 0.0f ? __builtin_inff() : 0.0f;
        l.sign[a] = d > 0.0f ? 1.0f : -1.0f;
        l.upper[a] = d > 0.0f ? 1 : 0;
        max_abs = ad > max_abs ? ad : max_abs;
        len2 += d * d;
    }
    l.inv_abs_dir[3] = 0.0f;
    l.never[3] = __builtin_inff();
    l.sign[3] = 1.0f;
    l.upper[3] = 0;
    // A ray that reaches a traversal has a non-zero direction (camera validation).
    l.inv_max_abs = 1.0f / max_abs;
    l.inv_length = 1.0f / __builtin_sqrtf(len2);
    l.inv_step = 1.0f / step;
    return l;
}

// The margin for a volume whose longest axis is `longest` voxels: |error of lattice_position|
// <= (|entry| + |dir * t|) * 2^-22 per axis, both terms below longest + 1, and two positions
// differ from their exact difference by at most twice that. leap_margin_test checks it.
HSO_INLINE float leap_margin(uint32_t longest) { return float(longest + 2) * 0x1p-19f; }

// 1 - 2^-20: shortens a leap's point count to absorb the rounding of the products that give it
// (leap_points here and its lanes twin, LaneRays::leap_points_lanes).
constexpr float kLeapShrink = 0.99999905f;

// Where an octant face outside the volume moves to when a ray's reach is measured (octant_reach,
// exact_reach): beyond anything a ray can travel, so the volume's own boundary decides.
constexpr float kFarFace = 1e9f;

// Lattice points to advance, given the distance `t` (in reference voxels, already shortened by
// the margin, possibly +inf) that the ray may travel from point k without leaving the region.
// Always >= 1 and never past the end of the lattice.
HSO_INLINE int64_t leap_points(const LeapRay &l, float t, int64_t k, int64_t count) {
    const int64_t remaining = count - k;
    const float m = t * l.inv_step * kLeapShrink;
    if (!(m >= 0.0f)) return 1;  // NaN cannot happen by construction; never trust it anyway
    if (!(m < float(remaining))) return remaining;
    return int64_t(m) + 1;
}

}  // namespace hso
