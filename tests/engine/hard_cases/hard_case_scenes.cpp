// The hard cases' shared volumes, cameras, scene lists and tables: see hard_case_scenes.h.
#include "hard_case_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hso_hard {

std::string fmt(double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

Volume face_volume(hso_voxel_type type, int32_t high) {
    return make_volume(type, 56, 48, 40, [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        if (x == 32 && y >= 8 && y < 40 && z >= 4 && z < 30) return high;
        if (y == 16 && x >= 36 && z < 20) return high * 3 / 5;
        if (z == 24 && x < 24 && y < 24) return high * 4 / 5;
        if (y == 32 && z == 32 && x >= 4 && x < 20) return high;
        if ((x == 8 && y == 8 && z == 8) || (x == 16 && y == 32 && z == 16) || (x == 24 && y == 24 && z == 24) ||
            (x == 55 && y == 0 && z == 39) || (x == 0 && y == 47 && z == 0))
            return high;
        const int dx = int(x) - 44, dy = int(y) - 36, dz = int(z) - 30;
        if (dx * dx + dy * dy + dz * dz <= 9) return high;
        return 0;
    });
}

Volume mixed_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, int32_t low, int32_t high,
                    uint32_t seed) {
    return make_volume(type, nx, ny, nz, [=](uint32_t x, uint32_t y, uint32_t z) -> int32_t {
        const double cx = (nx - 1) * 0.5, cy = (ny - 1) * 0.5, cz = (nz - 1) * 0.5;
        const double r = std::sqrt((x - cx) * (x - cx) / (cx * cx + 1) + (y - cy) * (y - cy) / (cy * cy + 1) +
                                   (z - cz) * (z - cz) / (cz * cz + 1));
        double f = r < 0.7 ? 0.8 * (1.0 - r / 0.7) : 0.0;
        const uint32_t h = hash3(x, y, z, seed);
        if ((h & 63) == 0) f = double((h >> 8) & 255) / 255.0;
        return low + int32_t(std::lround(f * double(high - low)));
    });
}

hso_render_desc desc_for(const hso_camera &c, float step, bool shade) {
    hso_render_desc rd{};
    rd.camera = c;
    rd.step = step;
    rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    return rd;
}

hso_camera axis_view(const Volume &v, int axis, int sign, double cu, double cw, double pitch, uint32_t n) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    hso_camera c{};
    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
    const double middle = 0.5 * (v.dims[axis] - 1);
    c.target[axis] = float(middle * v.spacing[axis]);
    c.position[axis] = float((middle - sign * (v.dims[axis] + 8.0)) * v.spacing[axis]);
    c.target[u] = c.position[u] = float(cu * v.spacing[u]);
    c.target[w] = c.position[w] = float(cw * v.spacing[w]);
    c.up[w] = 1.0f;
    c.view_height = float(n * pitch * v.spacing[w]);
    return c;
}

double box_diagonal(const Volume &v) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += double(v.dims[a]) * v.spacing[a] * v.dims[a] * v.spacing[a];
    return std::sqrt(d2);
}

void centre_of(const Volume &v, double c[3]) {
    for (int a = 0; a < 3; ++a) c[a] = 0.5 * (v.dims[a] - 1) * v.spacing[a];
}

std::vector<Scene> standard_scenes(const Volume &v, float step, uint32_t n) {
    std::vector<Scene> s;
    s.push_back({"default camera", desc_for(hso_camera{}, step), n, n});
    s.push_back({"oblique perspective", desc_for(orbit(v, 33, 21, 1.4, false), step, true), n, n});
    s.push_back({"oblique ortho from below", desc_for(orbit(v, 200, -40, 1.2, true), step), n, n});
    s.push_back({"close wide perspective", desc_for(orbit(v, 120, 10, 0.6, false, 100), step), n, n});
    s.push_back({"inside", desc_for(orbit(v, 300, 30, 0.1, false, 120), step), n, n});
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        // Pitch: enough to cover the volume; origins on integers (cu half-integer with n even).
        const uint32_t span = std::max(v.dims[u], v.dims[w]);
        double pitch = 1.0;
        while (pitch * 16 < span) pitch *= 2;
        // With n = 16 and pitch p, origins are c + (x - 7.5) * p: integers when c = 7.5 p + k.
        const double c_u = 7.5 * pitch + std::floor((double(v.dims[u]) - 16 * pitch) / 2);
        const double c_w = 7.5 * pitch + std::floor((double(v.dims[w]) - 16 * pitch) / 2);
        s.push_back({"axis " + std::to_string(axis) + " ortho on integers",
                     desc_for(axis_view(v, axis, axis == 1 ? -1 : 1, c_u, c_w, pitch, 16), step), 16, 16});
    }
    return s;
}

void run_scenes(const Rig &rig, const std::string &category, const std::string &prefix,
                const std::vector<Scene> &scenes, const Expect &x) {
    Expect each = x;
    each.visible = false;
    bool any = false;
    for (const Scene &s : scenes) any = check_scene(rig, category, prefix + " | " + s.what, s.rd, s.w, s.h, each) || any;
    if (x.visible) CHECK_MESSAGE(any, category << " | " << prefix << ": nothing is visible in any view");
}

Table table_from(float lo, float hi, const std::vector<float> &alphas) {
    Table t;
    t.lo = lo;
    t.hi = hi;
    for (size_t i = 0; i < alphas.size(); ++i) {
        const float f = alphas.size() > 1 ? float(i) / float(alphas.size() - 1) : 0.0f;
        t.rgba.insert(t.rgba.end(), {0.2f + 0.8f * f, 0.9f - 0.6f * f, 0.5f, alphas[i]});
    }
    return t;
}

Table single_entry(float lo, float hi, uint32_t entries, uint32_t which, float alpha) {
    std::vector<float> a(entries, 0.0f);
    a[which] = alpha;
    return table_from(lo, hi, a);
}

}  // namespace hso_hard
