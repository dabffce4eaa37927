#include "work_grid.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <utility>

namespace hso_tools {

namespace {

uint32_t cells_along(uint32_t dim, uint32_t cell) { return dim > 1 ? (dim - 1 + cell - 1) / cell : 1; }

// The cells whose (inclusive) voxel range holds voxel v: *a and, on a shared face, *b (= *a else).
void cells_of(uint32_t v, uint32_t cell, uint32_t n, uint32_t *a, uint32_t *b) {
    *a = std::min(v / cell, n - 1);
    *b = (v % cell == 0 && v > 0) ? v / cell - 1 : *a;
    if (*b >= n) *b = *a;
}

template <class T>
bool usable(T) { return true; }
template <>
bool usable<float>(float v) { return std::fabs(v) <= FLT_MAX; }  // false for NaN and inf

// One slice folded into per-slice cell ranges (cells[0] x cells[1]).
template <class T>
void fold_slice(const T *slice, const WorkGrid &g, float *slo, float *shi) {
    const uint32_t nx = g.dims[0], ny = g.dims[1], c = g.cell;
    for (uint32_t y = 0; y < ny; ++y) {
        const T *row = slice + size_t(y) * nx;
        uint32_t cy0, cy1;
        cells_of(y, c, g.cells[1], &cy0, &cy1);
        for (uint32_t cx = 0; cx < g.cells[0]; ++cx) {
            const uint32_t x0 = cx * c, x1 = cx + 1 == g.cells[0] ? nx - 1 : std::min((cx + 1) * c, nx - 1);
            float lo = FLT_MAX, hi = -FLT_MAX;
            for (uint32_t x = x0; x <= x1; ++x) {
                if (!usable(row[x])) continue;
                const float v = float(row[x]);
                lo = v < lo ? v : lo;
                hi = v > hi ? v : hi;
            }
            if (lo > hi) continue;
            for (uint32_t cy : {cy0, cy1}) {
                const size_t i = size_t(cy) * g.cells[0] + cx;
                slo[i] = std::min(slo[i], lo);
                shi[i] = std::max(shi[i], hi);
            }
        }
    }
}

}  // namespace

WorkGrid::WorkGrid(const uint32_t volume_dims[3]) {
    std::memcpy(dims, volume_dims, sizeof dims);
    for (cell = 2;; cell *= 2) {
        uint64_t n = 1;
        for (int a = 0; a < 3; ++a) n *= cells_along(dims[a], cell);
        if (n <= (uint64_t(1) << 21)) break;
    }
    for (int a = 0; a < 3; ++a) cells[a] = cells_along(dims[a], cell);
    const size_t n = size_t(cells[0]) * cells[1] * cells[2];
    lo.assign(n, FLT_MAX);
    hi.assign(n, -FLT_MAX);
}

void WorkGrid::add_slices(const void *voxels, hso_voxel_type type, uint32_t z_first, uint32_t count) {
    const size_t plane = size_t(cells[0]) * cells[1];
    std::vector<float> slo(plane), shi(plane);
    const size_t slice_voxels = size_t(dims[0]) * dims[1];
    for (uint32_t s = 0; s < count; ++s) {
        std::fill(slo.begin(), slo.end(), FLT_MAX);
        std::fill(shi.begin(), shi.end(), -FLT_MAX);
        const size_t at = s * slice_voxels;
        switch (type) {
            case HSO_VOXEL_UINT16: fold_slice(static_cast<const uint16_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
            case HSO_VOXEL_INT16: fold_slice(static_cast<const int16_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
            case HSO_VOXEL_FLOAT32: fold_slice(static_cast<const float *>(voxels) + at, *this, slo.data(), shi.data()); break;
            default: fold_slice(static_cast<const uint8_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
        }
        const uint32_t z = z_first + s;
        uint32_t cz0, cz1;
        cells_of(z, cell, cells[2], &cz0, &cz1);
        for (uint32_t cz : {cz0, cz1})
            for (size_t i = 0; i < plane; ++i) {
                lo[cz * plane + i] = std::min(lo[cz * plane + i], slo[i]);
                hi[cz * plane + i] = std::max(hi[cz * plane + i], shi[i]);
            }
    }
}

void WorkGrid::value_range(float *value_min, float *value_max) const {
    float a = FLT_MAX, b = -FLT_MAX;
    for (size_t i = 0; i < lo.size(); ++i) {
        a = std::min(a, lo[i]);
        b = std::max(b, hi[i]);
    }
    if (a > b) a = b = 0.0f;
    *value_min = a;
    *value_max = b;
}

namespace {

// The camera in the volume's index space as the engine sets it up (camera.cpp, make_ray): the
// frame built in the world, seen from the volume frame (direction D's transpose, the origin
// subtracted), lengths in voxels per axis; t counts reference voxels (the smallest spacing).
struct IndexCamera {
    double eye[3], forward[3], right[3], up[3];  // volume frame, world units
    double half_width, half_height;
    double spacing[3], reference;
    bool ortho;
};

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
    for (int b = 0; b < 3; ++b) {  // D^T v: column b of D is index axis b's world direction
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

}  // namespace

WorkMap estimate_work(const WorkGrid &g, const hso_transfer_function_desc &tf, const VolumeFile &volume,
                      const hso_render_desc &rd, uint32_t width, uint32_t height, const BrickLayout *bricks) {
    WorkMap map;
    std::memcpy(map.dims, g.dims, sizeof map.dims);
    map.cell = g.cell;
    std::memcpy(map.cells, g.cells, sizeof map.cells);
    map.weight.assign(g.lo.size(), 0.0);
    // Which cells the octree would sample: some value of their range has non-zero opacity
    // (entries counted, so a range is tested in O(1)); every cell without an accelerator.
    const uint32_t n = tf.entry_count;
    std::vector<uint32_t> opaque(n + 1, 0);
    for (uint32_t i = 0; i < n; ++i) opaque[i + 1] = opaque[i] + (tf.rgba[4 * i + 3] > 0.0f ? 1 : 0);
    const double wlo = tf.window_lo, scale = n > 1 ? double(n - 1) / (double(tf.window_hi) - double(tf.window_lo)) : 0.0;
    const double top = n > 0 ? double(n - 1) : 0.0;
    const auto position = [&](double v) { return std::min(std::max((v - wlo) * scale, 0.0), top); };
    // The engine classifies an octant by the bins of its range, not the range itself
    // (transfer_function.cpp, bin_node_ranges): 256 bins over the voxels' values (uint8: one a
    // value; 16-bit: the range over 256), 254 for float32, each taken whole, widened a little.
    float vmin, vmax;
    g.value_range(&vmin, &vmax);
    const bool is_float = volume.type == HSO_VOXEL_FLOAT32;
    const double base = volume.type == HSO_VOXEL_UINT8 ? 0.0 : double(vmin);
    const double span = is_float ? (vmax > vmin ? double(vmax) - double(vmin) : 1.0)
                                 : (volume.type == HSO_VOXEL_UINT8 ? 256.0 : double(vmax) - double(vmin) + 1.0);
    const double bins = is_float ? 254.0 : 256.0;
    const auto bin_low = [&](double v) {  // lower edge of v's bin
        const double b = std::min(std::floor((v - base) * bins / span), bins - 1);
        return base + std::max(b, 0.0) * span / bins;
    };
    const auto bin_high = [&](double v) {  // upper edge of v's bin
        const double b = std::min(std::floor((v - base) * bins / span), bins - 1);
        return base + (std::max(b, 0.0) + 1.0) * span / bins;
    };
    const double delta = std::max(std::fabs(base), std::fabs(base + span)) * std::ldexp(1.0, -20) + 1e-6;
    const auto visible_range = [&](float lo, float hi) {
        const double u0 = position(bin_low(lo) - delta), u1 = position(bin_high(hi) + delta);
        const double f = std::max(std::floor(u0 - 1e-3), 0.0), e = std::min(std::ceil(u1 + 1e-3), top);
        return opaque[uint32_t(e) + 1] > opaque[uint32_t(f)];
    };
    const double step = rd.step > 0 ? double(rd.step) : 0.5;
    std::vector<unsigned char> visible(g.lo.size(), 0);
    // Early termination, foreseen from each cell's range: a sample there has at least the
    // transfer function's least opacity over the range (samples blend the cell's voxels, so
    // their values lie in it; a sparse table of entry minima finds it) and at most the larger
    // of its ends' (monotone functions); a ray's transparency falls by the mean of the two per
    // point, step-corrected. At termination 1 the float opacity reaches 1 only through a
    // sample of opacity above 1/2 (below that, a + (1 - a) s rounds back to a once 1 - a is an
    // ulp or two), so only cells whose end opacity passes 1/2 can end a ray there.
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
    std::vector<float> alpha(g.lo.size(), 0.0f);
    std::vector<unsigned char> can_end(g.lo.size(), 0);
    for (size_t i = 0; i < visible.size(); ++i) {
        visible[i] = rd.accelerator == HSO_ACCEL_NONE || (n > 0 && g.lo[i] <= g.hi[i] && visible_range(g.lo[i], g.hi[i]));
        if (!visible[i] || n == 0 || !bricks || !(g.lo[i] <= g.hi[i])) continue;
        const double p0 = position(g.lo[i]), p1 = position(g.hi[i]), most = std::max(at(p0), at(p1));
        alpha[i] = float(corrected(0.5 * (least_opacity(p0, p1) + most)));
        can_end[i] = corrected(most) > 0.5;
    }
    // With bricks, early termination per brick: each ray's opacity starts again in every brick
    // (the engine's test is opacity >= termination; at 1, float opacity reaches 1 after a few
    // dozen dense samples), the brick of a cell being the one that owns its first voxel.
    std::vector<int32_t> owner(bricks ? g.lo.size() : 0, 0);
    if (bricks)
        for (size_t b = 0; b < bricks->bricks.size(); ++b) {
            const VoxelBox &box = bricks->bricks[b].owned;
            for (uint32_t cz = (box.first[2] + g.cell - 1) / g.cell; cz * g.cell < box.end[2] && cz < g.cells[2]; ++cz)
                for (uint32_t cy = (box.first[1] + g.cell - 1) / g.cell; cy * g.cell < box.end[1] && cy < g.cells[1]; ++cy)
                    for (uint32_t cx = (box.first[0] + g.cell - 1) / g.cell; cx * g.cell < box.end[0] && cx < g.cells[0]; ++cx)
                        owner[(size_t(cz) * g.cells[1] + cy) * g.cells[0] + cx] = int32_t(b);
        }
    const double termination = rd.termination_opacity > 0 ? double(rd.termination_opacity) : 0.99;
    const double stop = termination >= 1.0 ? std::ldexp(1.0, -24) : 1.0 - termination;  // transparency left

    // A proxy render: rays through a grid of pixels (about 256 x 256, each standing for the
    // pixels around it), each ray's lattice points counted into the cells they fall in (a
    // point at x blends voxels floor(x) and floor(x) + 1: cell floor(x) / cell), through the
    // volume box, the crop box and the clip planes as the engine cuts the ray.
    const IndexCamera cam = index_camera(rd.camera, volume, width, height);
    const uint32_t stride = std::max(1u, (std::max(width, height) + 511) / 512);
    const double weight = double(stride) * double(stride);
    double box_lo[3], box_hi[3];
    for (int a = 0; a < 3; ++a) {
        box_lo[a] = rd.crop ? double(rd.crop_box[2 * a]) - 0.5 : -0.5;
        box_hi[a] = rd.crop ? double(rd.crop_box[2 * a + 1]) + 0.5 : double(g.dims[a]) - 0.5;
    }
    // Clip planes in index space: n . (origin + D (idx * spacing)) + d >= 0.
    std::vector<std::array<double, 4>> planes;
    for (uint32_t k = 0; k < rd.clip_plane_count; ++k) {
        const float *pl = rd.clip_planes[k];
        std::array<double, 4> q{0, 0, 0, double(pl[3])};
        const Orientation &o = volume.orientation;
        for (int a = 0; a < 3; ++a) {
            if (o.given) q[3] += double(pl[a]) * o.origin[a];
            for (int b = 0; b < 3; ++b) q[size_t(b)] += double(pl[a]) * (o.given ? o.direction[a][b] : double(a == b)) * cam.spacing[b];
        }
        planes.push_back(q);
    }
    for (uint32_t py = stride / 2; py < height; py += stride)
        for (uint32_t px = stride / 2; px < width; px += stride) {
            const double sx = (2.0 * (px + 0.5) / width - 1.0) * cam.half_width;
            const double sy = (1.0 - 2.0 * (py + 0.5) / height) * cam.half_height;
            double origin[3], dir[3];
            for (int a = 0; a < 3; ++a) {
                origin[a] = cam.ortho ? cam.eye[a] + sx * cam.right[a] + sy * cam.up[a] : cam.eye[a];
                dir[a] = cam.ortho ? cam.forward[a] : cam.forward[a] + sx * cam.right[a] + sy * cam.up[a];
            }
            const double len = std::sqrt(dot(dir, dir));
            double o[3], d[3], t0 = 0, t1 = INFINITY;
            for (int a = 0; a < 3; ++a) {
                o[a] = origin[a] / cam.spacing[a];
                d[a] = dir[a] / len * cam.reference / cam.spacing[a];
                clip_slab(-0.5, double(g.dims[a]) - 0.5, o[a], d[a], &t0, &t1);
            }
            if (!(t0 <= t1)) continue;
            const double first = t0;  // the lattice: first + k * step (jitter left out)
            for (int a = 0; a < 3; ++a) clip_slab(box_lo[a], box_hi[a], o[a], d[a], &t0, &t1);
            for (const auto &q : planes) {  // q . (o + d t) + q3 >= 0
                const double at = q[0] * o[0] + q[1] * o[1] + q[2] * o[2] + q[3], slope = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
                if (slope == 0) {
                    if (at < 0) t1 = -INFINITY;
                } else if (slope > 0) {
                    t0 = std::max(t0, -at / slope);
                } else {
                    t1 = std::min(t1, -at / slope);
                }
            }
            if (!(t0 <= t1)) continue;
            // Lattice points with t in [t0, t1]: k from ceil((t0 - first) / step) to floor((t1 - first) / step).
            const auto points_below = [&](double t) { return std::ceil((t - first) / step); };
            const double k_end = std::floor((t1 - first) / step) + 1;
            // Walk the cells the ray crosses (a DDA on the cell boundaries x = c * cell).
            uint32_t c[3];
            const double mid = t0;
            for (int a = 0; a < 3; ++a) {
                const double x = std::floor(o[a] + d[a] * mid);
                c[a] = x < 0 ? 0 : std::min(uint32_t(x) / g.cell, g.cells[a] - 1);
            }
            double k_from = std::max(0.0, points_below(t0));
            double transparency = 1.0;
            int32_t brick = -1;
            while (k_from < k_end) {
                double t_next = INFINITY;
                int axis = -1;
                for (int a = 0; a < 3; ++a) {
                    double boundary;
                    if (d[a] > 0 && c[a] + 1 < g.cells[a]) boundary = double((c[a] + 1) * g.cell);
                    else if (d[a] < 0 && c[a] > 0) boundary = double(c[a] * g.cell);
                    else continue;
                    const double tb = (boundary - o[a]) / d[a];
                    if (tb < t_next) t_next = tb, axis = a;
                }
                const double k_to = axis < 0 ? k_end : std::min(k_end, std::max(k_from, points_below(t_next)));
                const size_t i = (size_t(c[2]) * g.cells[1] + c[1]) * g.cells[0] + c[0];
                if (bricks && owner[i] != brick) {
                    brick = owner[i];
                    transparency = 1.0;
                }
                if (visible[i] && transparency > stop) {
                    double points = k_to - k_from;
                    if (alpha[i] > 0) {
                        const double keep = 1.0 - double(alpha[i]);
                        if (termination < 1.0 || can_end[i]) {
                            // Points until the transparency left falls to `stop`, the last one counted.
                            const double until = keep > 0 ? std::ceil(std::log(stop / transparency) / std::log(keep)) : 1.0;
                            points = std::min(points, std::max(until, 1.0));
                            transparency = keep > 0 ? transparency * std::pow(keep, points) : 0.0;
                        } else {
                            transparency = std::max(transparency * std::pow(keep, points), 2 * stop);  // goes on
                        }
                    }
                    map.weight[i] += points * weight;
                }
                if (axis < 0) break;
                k_from = k_to;
                if (d[axis] > 0) ++c[axis];
                else --c[axis];
            }
        }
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
