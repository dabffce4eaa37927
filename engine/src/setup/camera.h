// Cameras: validating an hso_camera against the volume, and turning pixels into rays that are
// clipped to the volume box. Ray set-up runs in double so a far camera loses no precision.
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "base/config.h"
#include "base/ray.h"
#include "setup/ray_bounds.h"
#include "hso/hso.h"

namespace hso {

struct CameraFrame {
    bool orthographic;
    double eye[3];
    double forward[3], right[3], up[3];   // orthonormal, world space
    double half_width, half_height;       // image-plane half extents at distance 1 (perspective)
                                          // or in world units (orthographic)
    uint32_t width, height;
};

// Clipping (hso.h, CLIPPING) in index space: the crop box, and the planes m . p + d >= 0.
struct RayClip {
    bool active;
    double lo[3], hi[3];                   // crop box (the volume box when not cropping)
    uint32_t planes;
    double plane[HSO_MAX_CLIP_PLANES][4];  // m (the world normal times the spacing), d
};

// The volume box in index space and the maps between world, volume frame and index space.
struct RaySpace {
    double lo[3], hi[3];        // box: [-0.5, dim - 0.5]
    double spacing[3];          // volume frame = index * spacing
    double reference;           // smallest spacing: the unit of t and of the step
    bool oriented;              // world = origin + direction * volume frame (hso.h, ORIENTATION)
    double direction[3][3], origin[3];
    RayClip clip;
    // BRICKS (hso.h): lo and hi above are the global box; the brick owns [own_lo, own_hi) per
    // axis (closed where own_hi_closed), and local index = global index - offset.
    bool brick;
    double own_lo[3], own_hi[3], offset[3], local_hi[3];
    bool own_hi_closed[3];
};

RaySpace make_ray_space(const VolumeConfig &v);

// Checks the render desc's clip planes and crop box and puts them into space->clip.
// HSO_ERROR_INVALID_ARGUMENT for anything hso.h's CLIPPING refuses.
hso_status resolve_clipping(const hso_render_desc &d, const VolumeConfig &v, RaySpace *space);

// Resolves defaults and checks the camera. HSO_ERROR_INVALID_ARGUMENT for NaN/Inf or an
// out-of-range field of view or view height, HSO_ERROR_INVALID_CAMERA for a degenerate frame.
hso_status resolve_camera(const hso_camera &c, const RaySpace &space, uint32_t width,
                          uint32_t height, CameraFrame *out);

// Below this a direction component is treated as exactly zero: over the longest possible ray it
// would move the position by far less than one float ulp, and zero keeps 0 * inf out of the
// slab test and the leaps.
constexpr double kTinyDirection = 1e-20;

// The ray through the centre of pixel (x, y), clipped to the box (and to space.clip, and for a
// brick to its share of the lattice). count = 0 if it misses. With jitter its lattice starts
// pixel_jitter(x, y) steps past the entry. With bounds, first and end are narrowed to the points
// that may be visible (ray_bounds.h). The body is make_rays' (below), at W = 1.
void make_ray(const CameraFrame &cam, const RaySpace &space, uint32_t x, uint32_t y, double step,
              bool jitter, const RayBounds *bounds, Ray *out);

// Pixels x0 .. x1 - 1 of rows y0 .. y1 - 1.
struct PixelRect {
    uint32_t x0, y0, x1, y1;
};

// Points of the volume frame (index * spacing) to pixel coordinates, pixel (i, j)'s centre at
// (i, j): for footprints. Uses the camera's reciprocal basis, so needs no orthonormal frame (a
// volume's direction is orthonormal only to 1e-3). An orthographic eye is first moved along the
// view to the plane through `near` (a point of the volume frame): the same pixels, and no
// precision lost to an eye 10^18 voxels away.
struct ScreenProjection {
    bool valid;           // false: a degenerate basis (no footprint can be drawn)
    bool orthographic;
    double eye[3], rf[3], rr[3], ru[3], det;
    double half_width, half_height;
    uint32_t width, height;
    // to_pixel's constants: 1 / det, and pixels per unit of sx and sy.
    double inv_det, x_scale, y_scale;
    // False if p lies at or behind a perspective eye (its rays' footprint is then unbounded).
    bool to_pixel(const double p[3], double *x, double *y) const;
};
ScreenProjection screen_projection(const CameraFrame &cam, const double near[3]);

// Whether make_ray()'s rays, set up in double from the eye, stay within half a cell of the
// pixels' ideal rays (a few ulps of the largest coordinate it handles): then footprints and ray
// bounds drawn for the ideal rays hold for them. False only for an eye some 10^15 voxels away.
bool rays_near_ideal(const CameraFrame &cam, const RaySpace &space);

// The pixels whose rays can reach the volume (for a brick, its owned box; hso.h, BRICKS): the
// bounding rectangle of the box's projection, the box widened by a voxel and the rectangle by
// two pixels so that rounding never drops a ray that make_ray would let in. The whole image when
// a corner of the box lies at or behind a perspective eye, or when the rays may stray
// (rays_near_ideal). Every other ray misses: its pixel is the background, without setting the
// ray up.
PixelRect footprint(const CameraFrame &cam, const RaySpace &space);

// A fixed fraction in [0, 1) per pixel (an integer hash: the same on every run and machine).
HSO_INLINE double pixel_jitter(uint32_t x, uint32_t y) {
    uint32_t h = x * 0x9E3779B1u ^ (y + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    return double(h >> 8) * (1.0 / 16777216.0);
}

// make_ray's body for DL::W pixels of one image row at once, in double lanes: the SIMD kernels
// run it on their double lanes (traverse/ray_lanes.h), make_ray (camera.cpp) on scalar::DLanes,
// so each ray is the same at every level, bit for bit, by construction (issue 26: the scalar
// reference is the lane body at W = 1). Branches are selects that keep the value the branch
// would keep; an axis the ray does not move along is excluded by mask.

// Clipping (hso.h, CLIPPING) of DL::W rays: the crop box and the planes narrow the kept part of
// each lattice (the lattice does not move: the entry moves to its first kept point).
template <class DL>
HSO_INLINE void clip_rays(const RaySpace &space, const typename DL::M moving[3], const typename DL::D d[3],
                          typename DL::D step, typename DL::D e[3], typename DL::D *length, typename DL::M *hit) {
    using D = typename DL::D;
    using M = typename DL::M;
    const RayClip &clip = space.clip;
    D u0 = DL::set(0.0), u1 = *length;
    for (int a = 0; a < 3; ++a) {
        const M outside = (e[a] < DL::set(clip.lo[a])) | (e[a] > DL::set(clip.hi[a]));
        u1 = select((!moving[a]) & outside, DL::set(-1.0), u1);
        D ta = (DL::set(clip.lo[a]) - e[a]) / d[a], tb = (DL::set(clip.hi[a]) - e[a]) / d[a];
        const M swap = ta > tb;
        const D lo = select(swap, tb, ta), hi = select(swap, ta, tb);
        u0 = select(moving[a], max(lo, u0), u0);
        u1 = select(moving[a], min(hi, u1), u1);
    }
    for (uint32_t i = 0; i < clip.planes; ++i) {
        const double *m = clip.plane[i];
        const D f0 = DL::set(m[0]) * e[0] + DL::set(m[1]) * e[1] + DL::set(m[2]) * e[2] + DL::set(m[3]);
        const D fd = DL::set(m[0]) * d[0] + DL::set(m[1]) * d[1] + DL::set(m[2]) * d[2];
        const M parallel = (!(fd > DL::set(0.0))) & (!(fd < DL::set(0.0)));
        u1 = select(parallel & (f0 < DL::set(0.0)), DL::set(-1.0), u1);
        const D u = (DL::set(0.0) - f0) / fd;
        u0 = select(fd > DL::set(0.0), max(u, u0), u0);
        u1 = select(fd < DL::set(0.0), min(u, u1), u1);
    }
    const D first = (DL::set(0.0) - floor((DL::set(0.0) - u0) / step)) * step;
    *length = u1 - first;
    *hit = *hit & (u0 <= u1) & (first <= u1);
    for (int a = 0; a < 3; ++a) {
        e[a] = e[a] + d[a] * first;
        e[a] = select(e[a] < DL::set(space.lo[a]), DL::set(space.lo[a]),
                      select(e[a] > DL::set(space.hi[a]), DL::set(space.hi[a]), e[a]));
    }
}

// BRICKS in hso.h: the lattice points of DL::W rays that lie in the brick's half-open box. Each
// face gives a bound on k from the u where the ray crosses it; a face two bricks share gives
// both of them the same u (the same double expression), and one takes k >= its bound where the
// other takes k < it, so every point lies in exactly one brick. e becomes the local position of
// the brick's first lattice point, *points its lattice points.
template <class DL>
HSO_INLINE void brick_rays(const RaySpace &space, const typename DL::M moving[3], const typename DL::D d[3],
                           typename DL::D step, typename DL::D e[3], typename DL::D *points, typename DL::M *hit) {
    using D = typename DL::D;
    using M = typename DL::M;
    const D zero = DL::set(0.0), one = DL::set(1.0);
    D k_lo = zero, k_hi = *points;  // k in [k_lo, k_hi)
    for (int a = 0; a < 3; ++a) {
        const D lo = DL::set(space.own_lo[a]), hi = DL::set(space.own_hi[a]);
        const bool closed = space.own_hi_closed[a];
        M outside = (e[a] < lo) | (e[a] > hi);
        if (!closed) outside = outside | (e[a] == hi);
        k_hi = select((!moving[a]) & outside, k_lo, k_hi);
        const D at_lo = (lo - e[a]) / d[a] / step, at_hi = (hi - e[a]) / d[a] / step;
        const D ceil_lo = zero - floor(zero - at_lo), ceil_hi = zero - floor(zero - at_hi);
        const D past_lo = floor(at_lo) + one, past_hi = floor(at_hi) + one;
        const M up = d[a] > zero;  // in through lo (closed), out through hi; else the other way
        const D enter = select(up, ceil_lo, closed ? ceil_hi : past_hi);
        const D leave = select(up, closed ? past_hi : ceil_hi, past_lo);
        k_lo = select(moving[a], max(enter, k_lo), k_lo);
        k_hi = select(moving[a], min(leave, k_hi), k_hi);
    }
    *hit = *hit & (k_lo < k_hi);
    // + 0: a -0 becomes +0, as an integer would.
    const D first = (k_lo + zero) * step;
    for (int a = 0; a < 3; ++a) {
        const D local = e[a] + d[a] * first - DL::set(space.offset[a]);
        e[a] = select(local < DL::set(-0.5), DL::set(-0.5),
                      select(local > DL::set(space.local_hi[a]), DL::set(space.local_hi[a]), local));
    }
    *points = k_hi - k_lo;
}

// W rays as set_up_rays leaves them, in double lanes, before store_rays writes them as Rays: a
// row's set-up runs all its groups of W rays first and stores them after, so that the long
// chains of divisions of consecutive groups overlap instead of waiting behind each group's
// scalar stores.
template <int W>
struct RayLanes {
    alignas(64) double view[3][W], dir[3][W], entry[3][W], count[W], first[W], end[W];
    uint32_t hits;   // bit i: ray i meets the box
    bool none;       // no ray meets it: only view is set
};

// The rays through the centres of pixels (x0 + i, y), i = 0 .. n - 1 (n <= DL::W), into out
// (make_ray: camera.h), bounded by `bounds` unless it is nullptr. A ray that misses gets count 0.
template <class DL>
HSO_INLINE void set_up_rays(const CameraFrame &cam, const RaySpace &space, uint32_t x0, uint32_t n, uint32_t y,
                            double step, bool jitter, const RayBounds *bounds, RayLanes<DL::W> &out) {
    using D = typename DL::D;
    using M = typename DL::M;
    constexpr int W = DL::W;
    const D sx = ((DL::set(2.0) * (DL::index(x0) + DL::set(0.5)) / DL::set(double(cam.width))) - DL::set(1.0)) *
                 DL::set(cam.half_width);
    const double sy = (1.0 - 2.0 * (y + 0.5) / cam.height) * cam.half_height;
    D origin[3], dir[3];
    for (int a = 0; a < 3; ++a) {
        if (cam.orthographic) {
            origin[a] = DL::set(cam.eye[a]) + sx * DL::set(cam.right[a]) + DL::set(sy * cam.up[a]);
            dir[a] = DL::set(cam.forward[a]);
        } else {
            origin[a] = DL::set(cam.eye[a]);
            dir[a] = DL::set(cam.forward[a]) + sx * DL::set(cam.right[a]) + DL::set(sy * cam.up[a]);
        }
    }
    const D len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    D t0 = DL::set(0.0), t1 = DL::set(__builtin_inf());
    D o[3], d[3];
    M moving[3];
    for (int a = 0; a < 3; ++a) {
        DL::store(out.view[a], dir[a] / len);
        // x / 1 is x, bit for bit: most volumes have unit spacing, and a division is what this
        // set-up waits on.
        const bool unit = space.spacing[a] == 1.0;
        o[a] = unit ? origin[a] : origin[a] / DL::set(space.spacing[a]);
        d[a] = dir[a] / len * DL::set(space.reference);
        if (!unit) d[a] = d[a] / DL::set(space.spacing[a]);
        d[a] = select(abs(d[a]) < DL::set(kTinyDirection), DL::set(0.0), d[a]);  // also -0 to +0
        moving[a] = !(d[a] == DL::set(0.0));
        // The slab test. Where the ray does not move along a (d = +0), ta and tb are -inf and
        // +inf inside the slab, NaN on a face (max and min then keep t0 and t1: a > b ? a : b),
        // and both +inf or both -inf outside it, which empties [t0, t1]: a miss, as it must be.
        D ta = (DL::set(space.lo[a]) - o[a]) / d[a], tb = (DL::set(space.hi[a]) - o[a]) / d[a];
        const M swap = ta > tb;
        const D lo = select(swap, tb, ta), hi = select(swap, ta, tb);
        t0 = max(lo, t0);
        t1 = min(hi, t1);
    }
    if (jitter) {
        alignas(64) double offset[W];
        for (int i = 0; i < W; ++i) offset[i] = pixel_jitter(x0 + uint32_t(i), y) * step;
        t0 = t0 + DL::load(offset);
    }
    M hit = t0 <= t1;
    out.none = bits(hit) == 0;
    out.hits = 0;
    if (out.none) return;  // all of them miss the box (a row's ends): nothing more to set up
    D e[3];
    for (int a = 0; a < 3; ++a) {
        // Clamp the entry into the box: rounding must not put lattice point 0 outside it.
        e[a] = o[a] + d[a] * t0;
        e[a] = select(e[a] < DL::set(space.lo[a]), DL::set(space.lo[a]),
                      select(e[a] > DL::set(space.hi[a]), DL::set(space.hi[a]), e[a]));
    }
    // The path length through the box, measured from the entry point rather than as t1 - t0:
    // both of those are distances from the eye, and for an eye ~1e16 voxels away a double's ulp
    // there is as large as the box, so t1 - t0 could exceed the box's diagonal several times
    // over (lattice points far outside the box, sampling the clamped edge voxels). From the
    // entry, which lies in the box, the exit is exact to a few ulps of the box's size.
    D length = t1 - t0;
    for (int a = 0; a < 3; ++a) {
        const D face = select(d[a] > DL::set(0.0), DL::set(space.hi[a]), DL::set(space.lo[a]));
        length = select(moving[a], min((face - e[a]) / d[a], length), length);
    }
    length = max(length, DL::set(0.0));
    if (space.clip.active) clip_rays<DL>(space, moving, d, DL::set(step), e, &length, &hit);
    D points = floor(length / DL::set(step)) + DL::set(1.0);
    if (space.brick) brick_rays<DL>(space, moving, d, DL::set(step), e, &points, &hit);
    D first = DL::set(0.0), end = points;
    if (bounds) {
        // From the float position and direction the Ray stores, as the traversals see them.
        D fe[3], fd[3];
        for (int a = 0; a < 3; ++a) {
            fe[a] = round_to_float(e[a]);
            fd[a] = round_to_float(d[a]);
        }
        bound_rays<DL>(*bounds, x0, n, y, step, fe, fd, points, &first, &end);
    }
    for (int a = 0; a < 3; ++a) {
        DL::store(out.dir[a], d[a]);
        DL::store(out.entry[a], e[a]);
    }
    DL::store(out.count, points);
    DL::store(out.first, first);
    DL::store(out.end, end);
    out.hits = bits(hit);
}

// Rays 0 .. n - 1 of `in`, the pixels (x0 + i, y) of an image `width` pixels wide, into out[i].
template <int W>
HSO_INLINE void store_rays(const RayLanes<W> &in, uint32_t x0, uint32_t n, uint32_t y, uint32_t width, Ray *out) {
    for (uint32_t i = 0; i < n; ++i) {
        Ray &r = out[i];
        for (int a = 0; a < 3; ++a) r.view[a] = float(in.view[a][i]);
        r.pixel = y * width + x0 + i;
        if (in.none) {
            r.count = r.first = r.end = 0;
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            r.dir[a] = float(in.dir[a][i]);
            r.entry[a] = float(in.entry[a][i]);
        }
        const bool hit = (in.hits >> i) & 1;
        r.count = hit ? int64_t(in.count[i]) : 0;
        r.first = hit ? int64_t(in.first[i]) : 0;
        r.end = hit ? int64_t(in.end[i]) : 0;
    }
}

template <class DL>
HSO_INLINE void make_rays(const CameraFrame &cam, const RaySpace &space, uint32_t x0, uint32_t n, uint32_t y,
                          double step, bool jitter, const RayBounds *bounds, Ray *out) {
    RayLanes<DL::W> lanes;
    set_up_rays<DL>(cam, space, x0, n, y, step, jitter, bounds, lanes);
    store_rays(lanes, x0, n, y, cam.width, out);
}

}  // namespace hso
