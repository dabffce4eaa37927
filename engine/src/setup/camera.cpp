// Cameras and ray set-up: see camera.h.
#include "setup/camera.h"

#include <cmath>

#include "base/defaults.h"
#include "base/lanes_scalar.h"

namespace hso {
namespace {

struct V3 {
    double x, y, z;
};
V3 v3(const float a[3]) { return {a[0], a[1], a[2]}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 add(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 scale(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double length(V3 a) { return std::sqrt(dot(a, a)); }
bool finite3(const float a[3]) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }
bool zero3(const float a[3]) { return a[0] == 0.0f && a[1] == 0.0f && a[2] == 0.0f; }
// World and volume frame (hso.h, ORIENTATION): the direction matrix D and its transpose.
V3 volume_vector(const RaySpace &s, V3 w) {
    const double(*d)[3] = s.direction;
    return {d[0][0] * w.x + d[1][0] * w.y + d[2][0] * w.z, d[0][1] * w.x + d[1][1] * w.y + d[2][1] * w.z,
            d[0][2] * w.x + d[1][2] * w.y + d[2][2] * w.z};
}
V3 world_point(const RaySpace &s, V3 v) {
    const double(*d)[3] = s.direction;
    return {s.origin[0] + d[0][0] * v.x + d[0][1] * v.y + d[0][2] * v.z,
            s.origin[1] + d[1][0] * v.x + d[1][1] * v.y + d[1][2] * v.z,
            s.origin[2] + d[2][0] * v.x + d[2][1] * v.y + d[2][2] * v.z};
}
void store(double out[3], V3 a) {
    out[0] = a.x;
    out[1] = a.y;
    out[2] = a.z;
}

}  // namespace

RaySpace make_ray_space(const VolumeConfig &v) {
    RaySpace s{};
    s.reference = v.spacing[0];
    s.brick = v.brick;
    for (int a = 0; a < 3; ++a) {
        s.lo[a] = -0.5;
        s.hi[a] = double(v.global_dims[a]) - 0.5;
        s.own_lo[a] = double(v.owned_first[a]) - 0.5;
        s.own_hi[a] = double(v.owned_end[a]) - 0.5;
        s.own_hi_closed[a] = v.owned_end[a] == v.global_dims[a];
        s.offset[a] = double(v.offset[a]);
        s.local_hi[a] = double(v.dims[a]) - 0.5;
        s.spacing[a] = v.spacing[a];
        s.reference = v.spacing[a] < s.reference ? v.spacing[a] : s.reference;
        s.origin[a] = v.origin[a];
        for (int b = 0; b < 3; ++b) s.direction[a][b] = v.direction[a][b];
    }
    s.oriented = v.oriented;
    return s;
}

hso_status resolve_clipping(const hso_render_desc &d, const VolumeConfig &v, RaySpace *space) {
    RayClip &c = space->clip;
    c = RayClip{};
    if (d.clip_plane_count > HSO_MAX_CLIP_PLANES || d.crop > 1) return HSO_ERROR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < d.clip_plane_count; ++i) {
        const float *p = d.clip_planes[i];
        if (!finite3(p) || !std::isfinite(p[3]) || zero3(p)) return HSO_ERROR_INVALID_ARGUMENT;
        // World w = origin + D v, so n . w + d = (D^T n) . v + (n . origin + d); and the volume
        // frame v = index * spacing, so (D^T n) . v = (D^T n * spacing) . index.
        V3 n = v3(p);
        double offset = p[3];
        if (space->oriented) {
            offset += dot(n, V3{space->origin[0], space->origin[1], space->origin[2]});
            n = volume_vector(*space, n);
        }
        const double *m = &n.x;
        for (int a = 0; a < 3; ++a) c.plane[i][a] = m[a] * space->spacing[a];
        c.plane[i][3] = offset;
    }
    c.planes = d.clip_plane_count;
    for (int a = 0; a < 3; ++a) {
        c.lo[a] = space->lo[a];
        c.hi[a] = space->hi[a];
        if (!d.crop) continue;
        const uint32_t first = d.crop_box[2 * a], last = d.crop_box[2 * a + 1];
        if (first > last || last >= v.global_dims[a]) return HSO_ERROR_INVALID_ARGUMENT;
        c.lo[a] = double(first) - 0.5;
        c.hi[a] = double(last) + 0.5;
    }
    c.active = d.crop || c.planes > 0;
    return HSO_OK;
}

hso_status resolve_camera(const hso_camera &c, const RaySpace &space, uint32_t width,
                          uint32_t height, CameraFrame *out) {
    *out = CameraFrame{};
    if (!finite3(c.position) || !finite3(c.target) || !finite3(c.up) ||
        !std::isfinite(c.fov_y_degrees) || !std::isfinite(c.view_height))
        return HSO_ERROR_INVALID_ARGUMENT;
    const uint32_t projection = enum_bits(c.projection);
    if (projection > HSO_PROJECTION_ORTHOGRAPHIC) return HSO_ERROR_INVALID_ENUM;
    const double fov = c.fov_y_degrees == 0.0f ? kDefaultFovDegrees : c.fov_y_degrees;
    if (!(fov > 0.0 && fov <= 179.0) || c.view_height < 0.0f) return HSO_ERROR_INVALID_ARGUMENT;

    // The volume's box in its own frame, for the defaults (its centre taken to the world).
    V3 lo{}, hi{};
    double *l = &lo.x, *h = &hi.x;
    for (int a = 0; a < 3; ++a) {
        l[a] = space.lo[a] * space.spacing[a];
        h[a] = space.hi[a] * space.spacing[a];
    }
    const V3 centre = space.oriented ? world_point(space, scale(add(lo, hi), 0.5)) : scale(add(lo, hi), 0.5);
    const double diagonal = length(sub(hi, lo));

    V3 eye = v3(c.position), target = v3(c.target), up = v3(c.up);
    if (zero3(c.position) && zero3(c.target) && zero3(c.up)) {
        eye = sub(centre, V3{0.0, 0.0, kDefaultCameraDistance * diagonal});
        target = centre;
    }
    V3 forward = sub(target, eye);
    const double distance = length(forward);
    // Relative test: position and target must differ by more than float noise at their size.
    const double size = length(eye) + length(target);
    if (!(distance > 1e-6 * size) || distance == 0.0) return HSO_ERROR_INVALID_CAMERA;
    forward = scale(forward, 1.0 / distance);
    if (zero3(c.up)) up = std::fabs(forward.y) < 0.999 ? V3{0, 1, 0} : V3{0, 0, 1};
    V3 right = cross(forward, up);
    const double rl = length(right);
    if (!(rl > 1e-6 * length(up))) return HSO_ERROR_INVALID_CAMERA;
    right = scale(right, 1.0 / rl);
    up = cross(right, forward);
    if (space.oriented) {  // the frame, built in the world, seen from the volume frame
        const V3 o{space.origin[0], space.origin[1], space.origin[2]};
        eye = volume_vector(space, sub(eye, o));
        forward = volume_vector(space, forward);
        right = volume_vector(space, right);
        up = volume_vector(space, up);
    }

    out->orthographic = projection == HSO_PROJECTION_ORTHOGRAPHIC;
    store(out->eye, eye);
    store(out->forward, forward);
    store(out->right, right);
    store(out->up, up);
    const double aspect = double(width) / double(height);
    if (out->orthographic) {
        const double view = c.view_height == 0.0f ? diagonal : double(c.view_height);
        if (!(view > 0.0)) return HSO_ERROR_INVALID_ARGUMENT;
        out->half_height = 0.5 * view;
    } else {
        out->half_height = std::tan(0.5 * fov * 3.14159265358979323846 / 180.0);
    }
    out->half_width = out->half_height * aspect;
    out->width = width;
    out->height = height;
    return HSO_OK;
}

ScreenProjection screen_projection(const CameraFrame &cam, const double near[3]) {
    ScreenProjection s{};
    // A point's coordinates in the ray basis: p - eye = along F + sx R + sy U (perspective: the
    // ray of (sx / along, sy / along); orthographic: the ray of (sx, sy)).
    const V3 f{cam.forward[0], cam.forward[1], cam.forward[2]}, r{cam.right[0], cam.right[1], cam.right[2]},
        u{cam.up[0], cam.up[1], cam.up[2]};
    store(s.rf, cross(r, u));
    store(s.rr, cross(u, f));
    store(s.ru, cross(f, r));
    s.det = dot(f, cross(r, u));
    s.valid = std::fabs(s.det) > 0.5;
    s.orthographic = cam.orthographic;
    V3 eye{cam.eye[0], cam.eye[1], cam.eye[2]};
    if (cam.orthographic) eye = add(eye, scale(f, dot(sub(V3{near[0], near[1], near[2]}, eye), f)));
    store(s.eye, eye);
    s.half_width = cam.half_width;
    s.half_height = cam.half_height;
    s.width = cam.width;
    s.height = cam.height;
    s.inv_det = 1.0 / s.det;
    s.x_scale = 0.5 * double(cam.width) / cam.half_width;
    s.y_scale = 0.5 * double(cam.height) / cam.half_height;
    return s;
}

// One division per point (the ray bounds project every visible coarse octant's 8 corners each
// render): perspective, sx = (v . rr) / (v . rf), det cancelling; orthographic, (v . rr) / det.
// The footprints and bounds widen what this gives by a pixel, far more than its rounding.
bool ScreenProjection::to_pixel(const double p[3], double *x, double *y) const {
    const V3 v{p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    const double f = dot(v, V3{rf[0], rf[1], rf[2]});
    double sx = dot(v, V3{rr[0], rr[1], rr[2]}), sy = dot(v, V3{ru[0], ru[1], ru[2]});
    if (orthographic) {
        sx *= inv_det;
        sy *= inv_det;
    } else {
        // At or behind the eye: along = f / det is at most 1e-9 |v|.
        const double along = f * inv_det;
        if (!(along > 0.0) || !(along * along > 1e-18 * dot(v, v))) return false;
        const double q = 1.0 / f;
        sx *= q;
        sy *= q;
    }
    *x = sx * x_scale + (0.5 * width - 0.5);
    *y = (0.5 * height - 0.5) - sy * y_scale;
    return std::isfinite(*x) && std::isfinite(*y);
}

bool rays_near_ideal(const CameraFrame &cam, const RaySpace &space) {
    double largest = (cam.half_width + cam.half_height) / space.reference;
    for (int a = 0; a < 3; ++a) largest += std::fabs(cam.eye[a] / space.spacing[a]) + (space.hi[a] - space.lo[a]);
    return 256.0 * std::ldexp(largest, -53) < 0.5;
}

PixelRect footprint(const CameraFrame &cam, const RaySpace &space) {
    const PixelRect whole{0, 0, cam.width, cam.height};
    // (A brick's rays are set up on the global lattice; its footprint has always been drawn.)
    if (!space.brick && !rays_near_ideal(cam, space)) return whole;
    double centre[3];
    for (int a = 0; a < 3; ++a) centre[a] = 0.5 * (space.own_lo[a] + space.own_hi[a]) * space.spacing[a];
    const ScreenProjection screen = screen_projection(cam, centre);
    if (!screen.valid) return whole;
    double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
    for (int corner = 0; corner < 8; ++corner) {
        double p[3], x, y;
        for (int a = 0; a < 3; ++a)
            p[a] = ((corner >> a & 1) ? space.own_hi[a] + 1.0 : space.own_lo[a] - 1.0) * space.spacing[a];
        if (!screen.to_pixel(p, &x, &y)) return whole;
        x_lo = std::fmin(x_lo, x), x_hi = std::fmax(x_hi, x);
        y_lo = std::fmin(y_lo, y), y_hi = std::fmax(y_hi, y);
    }
    auto clamp = [](double v, uint32_t n) { return v < 0.0 ? 0u : (v > double(n) ? n : uint32_t(v)); };
    PixelRect rect{clamp(std::floor(x_lo) - 2.0, cam.width), clamp(std::floor(y_lo) - 2.0, cam.height),
                   clamp(std::ceil(x_hi) + 3.0, cam.width), clamp(std::ceil(y_hi) + 3.0, cam.height)};
    if (rect.x1 < rect.x0) rect.x1 = rect.x0;
    if (rect.y1 < rect.y0) rect.y1 = rect.y0;
    return rect;
}

void make_ray(const CameraFrame &cam, const RaySpace &space, uint32_t x, uint32_t y, double step,
              bool jitter, const RayBounds *bounds, Ray *out) {
    make_rays<scalar::DLanes>(cam, space, x, 1, y, step, jitter, bounds, out);
}

}  // namespace hso
