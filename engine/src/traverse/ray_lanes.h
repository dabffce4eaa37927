// make_ray() (camera.cpp) for DL::W pixels of one image row at once, in double lanes (the SIMD
// kernels only). Every lane performs make_ray's double operations in make_ray's order, and its
// branches as selects that keep the value make_ray would keep, so each ray is make_ray's, bit
// for bit: the same entry, direction, view and lattice count.
#pragma once

#include <cstdint>

#include "base/compiler.h"
#include "base/ray.h"
#include "setup/camera.h"
#include "setup/render_setup.h"

namespace hso {

// clip_ray() (camera.cpp) on DL::W rays, and the entry's move to the first kept point.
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

// brick_points() (camera.cpp) on DL::W rays, and make_ray's move to the brick's local indices:
// e becomes the local position of the brick's first lattice point, *points its lattice points.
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
        k_lo = select(moving[a], max(enter, k_lo), k_lo);  // fmax(k_lo, enter)
        k_hi = select(moving[a], min(leave, k_hi), k_hi);  // fmin(k_hi, leave)
    }
    *hit = *hit & (k_lo < k_hi);
    // make_ray converts k_lo to an integer and back: + 0 does that to a -0.
    const D first = (k_lo + zero) * step;
    for (int a = 0; a < 3; ++a) {
        const D local = e[a] + d[a] * first - DL::set(space.offset[a]);
        e[a] = select(local < DL::set(-0.5), DL::set(-0.5),
                      select(local > DL::set(space.local_hi[a]), DL::set(space.local_hi[a]), local));
    }
    *points = k_hi - k_lo;
}

// Rays of pixels (x0 + i, y), i = 0 .. n - 1 (n <= DL::W), into out[i].
template <class DL>
HSO_INLINE void make_rays(const CameraFrame &cam, const RaySpace &space, uint32_t x0, uint32_t n, uint32_t y,
                          double step, bool jitter, Ray *out) {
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
    alignas(64) double view[3][W];
    for (int a = 0; a < 3; ++a) {
        DL::store(view[a], dir[a] / len);
        o[a] = origin[a] / DL::set(space.spacing[a]);
        d[a] = dir[a] / len * DL::set(space.reference) / DL::set(space.spacing[a]);
        d[a] = select(abs(d[a]) < DL::set(kTinyDirection), DL::set(0.0), d[a]);  // also -0 to +0
        moving[a] = !(d[a] == DL::set(0.0));
        const M outside = (o[a] < DL::set(space.lo[a])) | (o[a] > DL::set(space.hi[a]));
        t1 = select((!moving[a]) & outside, DL::set(-1.0), t1);
        D ta = (DL::set(space.lo[a]) - o[a]) / d[a], tb = (DL::set(space.hi[a]) - o[a]) / d[a];
        const M swap = ta > tb;
        const D lo = select(swap, tb, ta), hi = select(swap, ta, tb);
        t0 = select(moving[a], max(lo, t0), t0);  // ta > t0 ? ta : t0
        t1 = select(moving[a], min(hi, t1), t1);  // tb < t1 ? tb : t1
    }
    if (jitter) {
        alignas(64) double offset[W];
        for (int i = 0; i < W; ++i) offset[i] = pixel_jitter(x0 + uint32_t(i), y) * step;
        t0 = t0 + DL::load(offset);
    }
    M hit = t0 <= t1;
    D e[3];
    for (int a = 0; a < 3; ++a) {
        // Clamp the entry into the box: rounding must not put lattice point 0 outside it.
        e[a] = o[a] + d[a] * t0;
        e[a] = select(e[a] < DL::set(space.lo[a]), DL::set(space.lo[a]),
                      select(e[a] > DL::set(space.hi[a]), DL::set(space.hi[a]), e[a]));
    }
    // The path length through the box, measured from the entry point (see make_ray).
    D length = t1 - t0;
    for (int a = 0; a < 3; ++a) {
        const D face = select(d[a] > DL::set(0.0), DL::set(space.hi[a]), DL::set(space.lo[a]));
        length = select(moving[a], min((face - e[a]) / d[a], length), length);  // exit < length ? exit : length
    }
    length = max(length, DL::set(0.0));
    if (space.clip.active) clip_rays<DL>(space, moving, d, DL::set(step), e, &length, &hit);
    D points = floor(length / DL::set(step)) + DL::set(1.0);
    if (space.brick) brick_rays<DL>(space, moving, d, DL::set(step), e, &points, &hit);
    alignas(64) double dd[3][W], ee[3][W], count[W];
    for (int a = 0; a < 3; ++a) {
        DL::store(dd[a], d[a]);
        DL::store(ee[a], e[a]);
    }
    DL::store(count, points);
    const uint32_t hits = bits(hit);
    for (uint32_t i = 0; i < n; ++i) {
        Ray &r = out[i];
        for (int a = 0; a < 3; ++a) {
            r.view[a] = float(view[a][i]);
            r.dir[a] = float(dd[a][i]);
            r.entry[a] = float(ee[a][i]);
        }
        r.count = (hits >> i) & 1 ? int64_t(count[i]) : 0;
        r.first = 0;
        r.end = r.count;
        r.pixel = y * cam.width + x0 + i;
    }
}

// The kernel's RowRays (kernel.h): make_rays over a row of up to a tile's pixels.
template <class L>
void row_rays(const PreparedRender &pr, uint32_t x0, uint32_t n, uint32_t y, Ray *out) {
    if constexpr (L::W > 1) {
        using DL = typename L::DLanes;
        for (uint32_t i = 0; i < n; i += DL::W) {
            const uint32_t m = n - i < uint32_t(DL::W) ? n - i : uint32_t(DL::W);
            make_rays<DL>(pr.camera, pr.space, x0 + i, m, y, pr.setup.step, pr.options.jitter, out + i);
        }
        return;
    }
    for (uint32_t i = 0; i < n; ++i) make_ray(pr.camera, pr.space, x0 + i, y, pr.setup.step, pr.options.jitter, out + i);
}

}  // namespace hso
