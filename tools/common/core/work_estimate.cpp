// estimate_work and cut_by_work (work_grid.h): a proxy render on the work grid, mirroring how
// the engine lays each ray's lattice (camera.cpp, make_ray), which octants its octree samples
// (transfer_function.cpp, bin_node_ranges) and when a ray terminates (integrate.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <utility>

#include "common/core/work_grid.h"

namespace hso_tools {

namespace {

double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void normalise(double v[3]) {
    const double n = std::sqrt(dot(v, v));
    if (n > 0)
        for (int a = 0; a < 3; ++a) v[a] /= n;
}

void cross(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

// What the octree makes of each cell: whether it samples it (some value of the cell's range,
// taken by the bins the engine classifies octants by, has non-zero opacity; every cell without
// an accelerator), and, for termination, the opacity of a sample there.
struct CellOptics {
    std::vector<unsigned char> visible, can_end;
    std::vector<float> alpha;  // step-corrected
};

CellOptics cell_optics(const WorkGrid &g, const hso_transfer_function_desc &tf, hso_voxel_type type,
                       bool every_cell, double step) {
    const uint32_t n = tf.entry_count;
    CellOptics out;
    out.visible.assign(g.lo.size(), every_cell ? 1 : 0);
    out.can_end.assign(g.lo.size(), 0);
    out.alpha.assign(g.lo.size(), 0.0f);
    if (n == 0) return out;
    std::vector<uint32_t> opaque(n + 1, 0);  // entries of non-zero opacity, counted
    for (uint32_t i = 0; i < n; ++i) opaque[i + 1] = opaque[i] + (tf.rgba[4 * i + 3] > 0.0f ? 1 : 0);
    const double wlo = tf.window_lo, top = double(n - 1);
    const double scale = n > 1 ? top / (double(tf.window_hi) - double(tf.window_lo)) : 0.0;
    const auto position = [&](double v) { return std::min(std::max((v - wlo) * scale, 0.0), top); };
    // The bins: 256 over the voxels' values (uint8: one a value; 16-bit: the range over 256),
    // 254 for float32, each taken whole and widened a little, as bin_node_ranges does.
    float vmin, vmax;
    g.value_range(&vmin, &vmax);
    const bool is_float = type == HSO_VOXEL_FLOAT32;
    const double base = type == HSO_VOXEL_UINT8 ? 0.0 : double(vmin);
    const double span = is_float ? (vmax > vmin ? double(vmax) - double(vmin) : 1.0)
                                 : (type == HSO_VOXEL_UINT8 ? 256.0 : double(vmax) - double(vmin) + 1.0);
    const double bins = is_float ? 254.0 : 256.0;
    const auto bin_edge = [&](double v, double upper) {
        const double b = std::max(std::min(std::floor((v - base) * bins / span), bins - 1), 0.0);
        return base + (b + upper) * span / bins;
    };
    const double delta = std::max(std::fabs(base), std::fabs(base + span)) * std::ldexp(1.0, -20) + 1e-6;
    // Termination, foreseen from each cell's range: a sample there has at least the function's
    // least opacity over the range (samples blend the cell's voxels, so their values lie in it;
    // a sparse table of entry minima finds it) and, the functions being mostly monotone, at most
    // the larger of its ends'; a ray's transparency falls by the mean of the two per point. At
    // termination 1 the float opacity reaches 1 only through a sample of opacity above 1/2
    // (below that, a + (1 - a) s rounds back to a once 1 - a is an ulp or two), so only cells
    // whose end opacity passes 1/2 can end a ray.
    std::vector<std::vector<float>> least(1, std::vector<float>(n));
    for (uint32_t i = 0; i < n; ++i) least[0][i] = tf.rgba[4 * i + 3];
    for (uint32_t k = 1; (1u << k) <= n; ++k) {
        least.emplace_back(n - (1u << k) + 1);
        for (uint32_t i = 0; i + (1u << k) <= n; ++i)
            least[k][i] = std::min(least[k - 1][i], least[k - 1][i + (1u << (k - 1))]);
    }
    const auto at = [&](double p) {  // the table's opacity at position p, as the engine blends it
        const uint32_t e0 = uint32_t(p), e1 = std::min(e0 + 1, n - 1);
        return double(tf.rgba[4 * e0 + 3]) + (p - e0) * (double(tf.rgba[4 * e1 + 3]) - double(tf.rgba[4 * e0 + 3]));
    };
    const auto least_opacity = [&](double p0, double p1) {
        double m = std::min(at(p0), at(p1));
        const uint32_t i = uint32_t(std::floor(p0)) + 1, j = uint32_t(std::ceil(p1)) - 1;  // entries inside
        if (i <= j && j < n) {
            uint32_t k = 0;
            while ((2u << k) <= j - i + 1) ++k;
            m = std::min(m, double(std::min(least[k][i], least[k][j + 1 - (1u << k)])));
        }
        return m;
    };
    const auto corrected = [&](double a) { return a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::max(a, 0.0), step); };
    for (size_t i = 0; i < g.lo.size(); ++i) {
        if (!(g.lo[i] <= g.hi[i])) continue;  // no finite voxel
        const double u0 = position(bin_edge(g.lo[i], 0) - delta), u1 = position(bin_edge(g.hi[i], 1) + delta);
        const double f = std::max(std::floor(u0 - 1e-3), 0.0), e = std::min(std::ceil(u1 + 1e-3), top);
        out.visible[i] |= opaque[uint32_t(e) + 1] > opaque[uint32_t(f)];
        if (!out.visible[i]) continue;
        const double p0 = position(g.lo[i]), p1 = position(g.hi[i]), most = std::max(at(p0), at(p1));
        out.alpha[i] = float(corrected(0.5 * (least_opacity(p0, p1) + most)));
        out.can_end[i] = corrected(most) > 0.5;
    }
    return out;
}

// The camera in the volume's index space as the engine sets it up: the frame built in the world
// (right = forward x up, up made perpendicular), seen from the volume frame (D's transpose, the
// origin subtracted); t counts reference voxels (the smallest spacing).
struct IndexCamera {
    double eye[3], forward[3], right[3], up[3];  // volume frame, world units
    double half_width, half_height;
    double spacing[3], reference;
    bool ortho;
};

IndexCamera index_camera(const hso_camera &c, const VolumeFile &volume, uint32_t width, uint32_t height) {
    IndexCamera k;
    double eye[3], forward[3], up[3], right[3];
    for (int a = 0; a < 3; ++a) {
        eye[a] = c.position[a];
        forward[a] = double(c.target[a]) - double(c.position[a]);
        up[a] = c.up[a];
        k.spacing[a] = volume.spacing[a];
    }
    k.reference = std::min(k.spacing[0], std::min(k.spacing[1], k.spacing[2]));
    normalise(forward);
    cross(forward, up, right);
    normalise(right);
    cross(right, forward, up);
    const Orientation &o = volume.orientation;
    for (int b = 0; b < 3; ++b) {  // column b of D is index axis b's world direction
        k.eye[b] = k.forward[b] = k.right[b] = k.up[b] = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = o.given ? o.direction[a][b] : double(a == b);
            k.eye[b] += d * (eye[a] - (o.given ? o.origin[a] : 0.0));
            k.forward[b] += d * forward[a];
            k.right[b] += d * right[a];
            k.up[b] += d * up[a];
        }
    }
    k.ortho = c.projection == HSO_PROJECTION_ORTHOGRAPHIC;
    if (k.ortho) {
        double centre[3], diagonal;
        world_centre(volume, centre, &diagonal);
        k.half_height = 0.5 * (c.view_height > 0 ? double(c.view_height) : diagonal);
    } else {
        const double fov = c.fov_y_degrees > 0 ? double(c.fov_y_degrees) : 30.0;
        k.half_height = std::tan(0.5 * fov * 3.14159265358979323846 / 180.0);
    }
    k.half_width = k.half_height * double(width) / double(height);
    return k;
}

// Narrows [*t0, *t1] to where o + d t lies in [lo, hi] (one axis).
void clip_slab(double lo, double hi, double o, double d, double *t0, double *t1) {
    if (d == 0.0) {
        if (o < lo || o > hi) *t1 = -INFINITY;
        return;
    }
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    *t0 = std::max(*t0, a);
    *t1 = std::min(*t1, b);
}

// One pixel's ray in index space, its lattice first + k * step (jitter left out), and the part
// [t0, t1] the crop box and the clip planes keep. False when nothing is kept.
struct ProxyRay {
    double o[3], d[3], first, t0, t1;
};

bool proxy_ray(const IndexCamera &cam, const WorkGrid &g, const hso_render_desc &rd,
               const std::vector<std::array<double, 4>> &planes, uint32_t px, uint32_t py, uint32_t width,
               uint32_t height, ProxyRay *r) {
    const double sx = (2.0 * (px + 0.5) / width - 1.0) * cam.half_width;
    const double sy = (1.0 - 2.0 * (py + 0.5) / height) * cam.half_height;
    double origin[3], dir[3];
    for (int a = 0; a < 3; ++a) {
        origin[a] = cam.ortho ? cam.eye[a] + sx * cam.right[a] + sy * cam.up[a] : cam.eye[a];
        dir[a] = cam.ortho ? cam.forward[a] : cam.forward[a] + sx * cam.right[a] + sy * cam.up[a];
    }
    const double len = std::sqrt(dot(dir, dir));
    r->t0 = 0, r->t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
        r->o[a] = origin[a] / cam.spacing[a];
        r->d[a] = dir[a] / len * cam.reference / cam.spacing[a];
        clip_slab(-0.5, double(g.dims[a]) - 0.5, r->o[a], r->d[a], &r->t0, &r->t1);
    }
    if (!(r->t0 <= r->t1)) return false;
    r->first = r->t0;
    for (int a = 0; a < 3 && rd.crop; ++a)
        clip_slab(double(rd.crop_box[2 * a]) - 0.5, double(rd.crop_box[2 * a + 1]) + 0.5, r->o[a], r->d[a], &r->t0,
                  &r->t1);
    for (const auto &q : planes) {  // q . (o + d t) + q3 >= 0
        const double at = q[0] * r->o[0] + q[1] * r->o[1] + q[2] * r->o[2] + q[3];
        const double slope = q[0] * r->d[0] + q[1] * r->d[1] + q[2] * r->d[2];
        if (slope == 0) {
            if (at < 0) r->t1 = -INFINITY;
        } else if (slope > 0) {
            r->t0 = std::max(r->t0, -at / slope);
        } else {
            r->t1 = std::min(r->t1, -at / slope);
        }
    }
    return r->t0 <= r->t1;
}

// Counts the ray's lattice points into the cells they fall in (a point at x blends voxels
// floor(x) and floor(x) + 1: cell floor(x) / cell), walking the cell boundaries x = c * cell;
// with `owner` (a cell's brick), each brick's opacity starts again, as each brick's render does.
void count_ray(const ProxyRay &r, const WorkGrid &g, const CellOptics &optics, const std::vector<int32_t> &owner,
               double step, double termination, double weight, WorkMap *map) {
    const double stop = termination >= 1.0 ? std::ldexp(1.0, -24) : 1.0 - termination;  // transparency left
    const auto points_below = [&](double t) { return std::ceil((t - r.first) / step); };
    const double k_end = std::floor((r.t1 - r.first) / step) + 1;
    uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
        const double x = std::floor(r.o[a] + r.d[a] * r.t0);
        c[a] = x < 0 ? 0 : std::min(uint32_t(x) / g.cell, g.cells[a] - 1);
    }
    double k_from = std::max(0.0, points_below(r.t0)), transparency = 1.0;
    int32_t brick = -1;
    while (k_from < k_end) {
        double t_next = INFINITY;
        int axis = -1;
        for (int a = 0; a < 3; ++a) {
            double boundary;
            if (r.d[a] > 0 && c[a] + 1 < g.cells[a]) boundary = double((c[a] + 1) * g.cell);
            else if (r.d[a] < 0 && c[a] > 0) boundary = double(c[a] * g.cell);
            else continue;
            const double tb = (boundary - r.o[a]) / r.d[a];
            if (tb < t_next) t_next = tb, axis = a;
        }
        const double k_to = axis < 0 ? k_end : std::min(k_end, std::max(k_from, points_below(t_next)));
        const size_t i = (size_t(c[2]) * g.cells[1] + c[1]) * g.cells[0] + c[0];
        if (!owner.empty() && owner[i] != brick) {
            brick = owner[i];
            transparency = 1.0;
        }
        if (optics.visible[i] && transparency > stop) {
            double points = k_to - k_from;
            if (!owner.empty() && optics.alpha[i] > 0) {
                const double keep = 1.0 - double(optics.alpha[i]);
                if (termination < 1.0 || optics.can_end[i]) {
                    // Points until the transparency left falls to `stop`, the last one counted.
                    const double until = keep > 0 ? std::ceil(std::log(stop / transparency) / std::log(keep)) : 1.0;
                    points = std::min(points, std::max(until, 1.0));
                    transparency = keep > 0 ? transparency * std::pow(keep, points) : 0.0;
                } else {
                    transparency = std::max(transparency * std::pow(keep, points), 2 * stop);  // goes on
                }
            }
            map->weight[i] += points * weight;
        }
        if (axis < 0) break;
        k_from = k_to;
        if (r.d[axis] > 0) ++c[axis];
        else --c[axis];
    }
}

}  // namespace

WorkMap estimate_work(const WorkGrid &g, const hso_transfer_function_desc &tf, const VolumeFile &volume,
                      const hso_render_desc &rd, uint32_t width, uint32_t height, const BrickLayout *bricks) {
    WorkMap map;
    std::memcpy(map.dims, g.dims, sizeof map.dims);
    map.cell = g.cell;
    std::memcpy(map.cells, g.cells, sizeof map.cells);
    map.weight.assign(g.lo.size(), 0.0);
    const double step = rd.step > 0 ? double(rd.step) : 0.5;
    const CellOptics optics = cell_optics(g, tf, volume.type, rd.accelerator == HSO_ACCEL_NONE, step);
    // A cell's brick: the one that owns its first voxel.
    std::vector<int32_t> owner(bricks ? g.lo.size() : 0, 0);
    for (size_t b = 0; bricks && b < bricks->bricks.size(); ++b) {
        const VoxelBox &box = bricks->bricks[b].owned;
        for (uint32_t cz = (box.first[2] + g.cell - 1) / g.cell; cz * g.cell < box.end[2] && cz < g.cells[2]; ++cz)
            for (uint32_t cy = (box.first[1] + g.cell - 1) / g.cell; cy * g.cell < box.end[1] && cy < g.cells[1]; ++cy)
                for (uint32_t cx = (box.first[0] + g.cell - 1) / g.cell; cx * g.cell < box.end[0] && cx < g.cells[0]; ++cx)
                    owner[(size_t(cz) * g.cells[1] + cy) * g.cells[0] + cx] = int32_t(b);
    }
    const IndexCamera cam = index_camera(rd.camera, volume, width, height);
    // Clip planes in index space: n . (origin + D (idx * spacing)) + d >= 0.
    std::vector<std::array<double, 4>> planes;
    for (uint32_t k = 0; k < rd.clip_plane_count; ++k) {
        const float *pl = rd.clip_planes[k];
        std::array<double, 4> q{0, 0, 0, double(pl[3])};
        const Orientation &o = volume.orientation;
        for (int a = 0; a < 3; ++a) {
            if (o.given) q[3] += double(pl[a]) * o.origin[a];
            for (int b = 0; b < 3; ++b)
                q[size_t(b)] += double(pl[a]) * (o.given ? o.direction[a][b] : double(a == b)) * cam.spacing[b];
        }
        planes.push_back(q);
    }
    // Every pixel's ray up to 512 x 512; beyond, a grid of them, each standing for its neighbours.
    const uint32_t stride = std::max(1u, (std::max(width, height) + 511) / 512);
    const double termination = rd.termination_opacity > 0 ? double(rd.termination_opacity) : 0.99;
    ProxyRay ray;
    for (uint32_t py = stride / 2; py < height; py += stride)
        for (uint32_t px = stride / 2; px < width; px += stride)
            if (proxy_ray(cam, g, rd, planes, px, py, width, height, &ray))
                count_ray(ray, g, optics, owner, step, termination, double(stride) * stride, &map);
    return map;
}

BrickLayout cut_by_work(const WorkGrid &grid, const hso_transfer_function_desc &tf, const VolumeFile &volume,
                        const hso_render_desc &render, uint32_t width, uint32_t height,
                        const std::function<BrickLayout(const WorkMap &)> &cut, WorkMap *work) {
    WorkMap estimate = estimate_work(grid, tf, volume, render, width, height);
    BrickLayout layout = cut(estimate);
    for (int refine = 0; refine < 2; ++refine) {
        estimate = estimate_work(grid, tf, volume, render, width, height, &layout);
        layout = cut(estimate);
    }
    if (work) *work = std::move(estimate);
    return layout;
}

}  // namespace hso_tools
