// Cameras: validating an hso_camera against the volume, and turning pixels into rays that are
// clipped to the volume box. Ray set-up runs in double so a far camera loses no precision.
#pragma once

#include <cstdint>

#include "base/config.h"
#include "base/ray.h"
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

// Clips a ray at index-space point e (in the box), moving by d per reference voxel, whose
// lattice runs `length` reference voxels from e. False if no lattice point is kept; else
// *first: where the first kept point lies (a whole number of steps from e) and *length: how
// far the kept points run from it.
bool clip_ray(const RayClip &clip, const double e[3], const double d[3], double step, double *first,
              double *length);

// Resolves defaults and checks the camera. HSO_ERROR_INVALID_ARGUMENT for NaN/Inf or an
// out-of-range field of view or view height, HSO_ERROR_INVALID_CAMERA for a degenerate frame.
hso_status resolve_camera(const hso_camera &c, const RaySpace &space, uint32_t width,
                          uint32_t height, CameraFrame *out);

// Below this a direction component is treated as exactly zero: over the longest possible ray it
// would move the position by far less than one float ulp, and zero keeps 0 * inf out of the
// slab test and the leaps.
constexpr double kTinyDirection = 1e-20;

// The ray through the centre of pixel (x, y), clipped to the box. count = 0 if it misses. With
// jitter its lattice starts pixel_jitter(x, y) steps past the entry.
void make_ray(const CameraFrame &cam, const RaySpace &space, uint32_t x, uint32_t y, double step,
              bool jitter, Ray *out);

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
double pixel_jitter(uint32_t x, uint32_t y);

}  // namespace hso
