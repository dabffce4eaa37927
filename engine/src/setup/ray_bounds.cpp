// Ray bounds: see ray_bounds.h. (The per-render tables are built in render/ray_bounds_build.cpp.)
#include "setup/ray_bounds.h"

#include <cmath>

namespace hso {

void bound_ray(const RayBounds &b, uint32_t x, uint32_t y, float step, Ray *ray) {
    const uint32_t c = (y / b.block) * b.columns + x / b.block;
    const double nearest = double(b.near_depth[c]) + b.base, farthest = double(b.far_depth[c]) + b.base;
    if (!(nearest <= farthest)) {  // no visible octant covers the block
        ray->first = ray->end = ray->count;
        return;
    }
    // The ray's depth at t lies in [low + rate t, high + rate t].
    double v[3], d[3], len2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        v[a] = double(ray->entry[a]) - b.eye[a];
        d[a] = double(ray->dir[a]);
        len2 += d[a] * d[a];
    }
    double high, low, rate;
    if (b.orthographic) {
        high = low = v[0] * b.axis[0] + v[1] * b.axis[1] + v[2] * b.axis[2];
        rate = d[0] * b.axis[0] + d[1] * b.axis[1] + d[2] * b.axis[2];
    } else {
        rate = std::sqrt(len2);
        high = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        low = (v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / rate;
    }
    if (!(rate > 0.0) || !std::isfinite(high) || !std::isfinite(low)) return;
    // Lattice points per unit of depth (the rounding of this product and of the divisions above
    // is far inside the slack).
    const double per_depth = 1.0 / (rate * double(step));
    const double slack = kBoundSlack + 1e-9 * std::fabs(high);
    // Points k < first: depth < nearest; points k >= end: depth > farthest.
    const double first = std::floor((nearest - slack - high) * per_depth);
    const double end = std::floor((farthest + slack - low) * per_depth) + 2.0;
    const double count = double(ray->count);
    ray->first = first > 0.0 ? int64_t(first < count ? first : count) : 0;
    ray->end = end < count ? (end > double(ray->first) ? int64_t(end) : ray->first) : ray->count;
}

}  // namespace hso
