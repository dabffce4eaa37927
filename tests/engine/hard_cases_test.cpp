// Hard cases for numerical stability (issue 5). Every scene goes through hso_hard::check_scene
// (tests/engine/hard_cases/hard_case_check.h): every accelerator x leap mode x resume policy equals
// HSO_ACCEL_NONE bit for bit on RGBA32F, no NaN/Inf, every ray's work bounded.
//
// Categories: ray directions (exactly along axes, face and space diagonals, components +0, -0,
// denormal, 1e-12, 1e-7 off an octant face; orthographic origins exactly on octant faces, edges
// and corners at every level), geometry (tangent to the box, through its edges and corners,
// camera inside / inside an opaque region / on a face, edge or corner, very far with a tiny
// field of view, absurdly far, very close with a wide one), volumes (1^3, 2^3, slabs, prime
// and non-power-of-two dims, anisotropic spacing, 65535-long volumes, the largest dims as a
// memory query), data (all zero, all maximum, a lone voxel at node corners in an empty 96^3,
// checkerboard, salt noise, negative int16), transfer functions (transparent, opaque, one
// entry, 1e-6, exactly 1, windows narrower than one voxel value), steps 1/1024 .. 64.
// Images are small (8 .. 48 pixels a side) so the suite stays cheap under the sanitizers.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hard_cases/hard_case_check.h"

using namespace hso_hard;

namespace {

const float kDenormal = 1e-40f;

std::string fmt(double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

// ------------------------------------------------------------------------------------------
// Volumes
// ------------------------------------------------------------------------------------------

// Features placed exactly where space leaping is fragile: one-voxel planes on octant faces
// (x = 32 is a level-5 face, y = 16 a level-4 face, z = 24 a half-skewed level-4 face), a line
// along an octant edge (y = z = 32), lone voxels on node corners (including the volume's own
// corners) and a small ball. 56 x 48 x 40 voxels.
Volume face_volume(hso_voxel_type type = HSO_VOXEL_UINT8, int32_t high = 200) {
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

// Smooth ball plus sparse noise, scaled to [0, high] (or [low, high] for signed data).
Volume mixed_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, int32_t low, int32_t high,
                    uint32_t seed = 1) {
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

// ------------------------------------------------------------------------------------------
// Cameras
// ------------------------------------------------------------------------------------------

hso_render_desc desc_for(const hso_camera &c, float step = 0.0f, bool shade = false) {
    hso_render_desc rd{};
    rd.camera = c;
    rd.step = step;
    rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    return rd;
}

// Orthographic view along sign * axis. The image (n x n, n a power of two, pitch a power of
// two) is centred at index coordinates (cu, cw) on the other two axes, so pixel x of the row
// axis starts at cu + (x + 0.5 - n / 2) * pitch exactly: with cu = 7.25 and pitch 0.5 the ray
// origins run -0.5, 0, 0.5, ..., 15 (the box face, every cell face, every voxel centre).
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

// A handful of ordinary views of any volume: default, oblique perspective and orthographic,
// the three axes (pixel centres on integers), from inside.
struct Scene {
    std::string what;
    hso_render_desc rd;
    uint32_t w, h;
};

std::vector<Scene> standard_scenes(const Volume &v, float step = 0.0f, uint32_t n = 24) {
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

// Runs a group of scenes; x.visible asks that at least one of them shows something.
void run_scenes(const Rig &rig, const std::string &category, const std::string &prefix,
                const std::vector<Scene> &scenes, const Expect &x = {}) {
    Expect each = x;
    each.visible = false;
    bool any = false;
    for (const Scene &s : scenes) any = check_scene(rig, category, prefix + " | " + s.what, s.rd, s.w, s.h, each) || any;
    if (x.visible) CHECK_MESSAGE(any, category << " | " << prefix << ": nothing is visible in any view");
}

// ------------------------------------------------------------------------------------------
// Transfer functions
// ------------------------------------------------------------------------------------------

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

}  // namespace

// ==========================================================================================
// Ray directions
// ==========================================================================================

TEST_CASE("directions: orthographic along each axis, origins on octant faces, edges and corners") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    for (int tf = 0; tf < 2; ++tf) {
        const bool iso = tf == 1;
        rig.table(iso ? band_table(0, 255, 100, 255, 1.0f) : ramp_table(0, 255, 0.5f));
        for (int axis = 0; axis < 3; ++axis)
            for (int sign : {1, -1}) {
                const int u = (axis + 1) % 3, w = (axis + 2) % 3;
                struct Window {
                    const char *what;
                    double cu, cw, pitch;
                };
                const Window windows[] = {
                    // -0.5 .. 15 in halves: the box's lower faces and edge, every cell face.
                    {"low corner, pitch 1/2", 7.25, 7.25, 0.5},
                    // dims - 16 .. dims - 0.5: the upper faces and edge.
                    {"high corner, pitch 1/2", v.dims[u] - 8.25, v.dims[w] - 8.25, 0.5},
                    // integers around the middle.
                    {"middle, pitch 1", std::floor(v.dims[u] / 2.0) + 0.5, std::floor(v.dims[w] / 2.0) + 0.5, 1.0},
                    // 0, 2, ..., 62: every even face, edges of octants at levels 1..5.
                    {"coarse, pitch 2", 31.0, 31.0, 2.0},
                };
                for (const Window &win : windows) {
                    const std::string what = std::string(iso ? "iso" : "translucent") + " axis " + std::to_string(axis) +
                                             (sign > 0 ? "+" : "-") + " " + win.what;
                    check_scene(rig, "directions: axis-aligned", what,
                                desc_for(axis_view(v, axis, sign, win.cu, win.cw, win.pitch, 32), iso ? 1.0f : 0.5f, iso),
                                32, 32);
                }
            }
    }
}

TEST_CASE("directions: face and space diagonals, orthographic and perspective") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(band_table(0, 255, 100, 255, 0.7f));
    double c[3];
    centre_of(v, c);
    // Centres on integers so the diagonal planes pass through octant edges and corners.
    for (double &x : c) x = std::floor(x);
    const double diag = box_diagonal(v);
    const double dirs[][3] = {{1, 1, 0},  {1, -1, 0}, {0, 1, 1},  {1, 0, -1}, {-1, -1, 0},
                              {0, -1, 1}, {1, 1, 1},  {1, 1, -1}, {-1, 1, 1}, {-1, -1, -1}};
    for (const auto &d : dirs) {
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double eye[3], up[3] = {0, 0, 1};
        if (d[2] != 0 && d[0] == 0) up[0] = 1, up[2] = 0;
        for (int a = 0; a < 3; ++a) eye[a] = c[a] - 2.0 * diag * d[a] / len;
        const std::string name = fmt(d[0]) + "," + fmt(d[1]) + "," + fmt(d[2]);
        // Orthographic: with pitch sqrt(2)/2 (face diagonals) the origins step by half voxels.
        check_scene(rig, "directions: diagonals", "ortho " + name,
                    desc_for(look(true, eye, c, up, 32 * std::sqrt(2.0) * 0.5), 0.5f, true), 32, 32);
        check_scene(rig, "directions: diagonals", "perspective " + name,
                    desc_for(look(false, eye, c, up, 25.0), 1.0f), 33, 33);  // odd: the centre ray is exact
    }
}

TEST_CASE("directions: components +0, -0, denormal, 1e-12 and 1e-7 (no NaN, no endless loop)") {
    // The camera sits at 0 on the two minor axes (so their tiny direction components are
    // exactly representable), its image centred there: the quarter with u, w >= 0 hits.
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(ramp_table(0, 255, 0.4f));
    const float tiny[] = {0.0f, -0.0f, kDenormal, -kDenormal, 1e-12f, -1e-12f, 1e-7f, -1e-7f};
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {1, -1}) {
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            for (float t : tiny) {
                const float pairs[][2] = {{t, t}, {t, 0.0f}, {-0.0f, -t}};
                for (const auto &p : pairs) {
                    hso_camera c{};
                    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
                    const float length = 128.0f;
                    c.position[axis] = sign > 0 ? -20.0f : float(v.dims[axis]) + 20.0f;
                    c.target[axis] = c.position[axis] + float(sign) * length;
                    c.position[u] = 0.0f;
                    c.position[w] = 0.0f;
                    c.target[u] = p[0] * length;
                    c.target[w] = p[1] * length;
                    c.up[w] = 1.0f;
                    c.view_height = 23.0f;  // odd size, pitch 1: origins on integers -11 .. 11
                    const std::string what = "axis " + std::to_string(axis) + (sign > 0 ? "+" : "-") + " components " +
                                             fmt(p[0]) + (std::signbit(p[0]) ? "(-)" : "") + ", " + fmt(p[1]) +
                                             (std::signbit(p[1]) ? "(-)" : "");
                    check_scene(rig, "directions: tiny components", what, desc_for(c, 0.5f), 23, 23);
                    // Perspective from the same place: the centre ray has exactly these components.
                    c.projection = HSO_PROJECTION_PERSPECTIVE;
                    c.fov_y_degrees = 60.0f;
                    if (t == 0.0f || std::fabs(t) == kDenormal)
                        check_scene(rig, "directions: tiny components", "perspective " + what, desc_for(c, 1.0f), 15,
                                    15);
                }
            }
        }
}

TEST_CASE("directions: rays nearly parallel to octant faces (1e-7 off), crossing them mid-volume") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(band_table(0, 255, 60, 255, 0.8f));
    for (int axis = 0; axis < 3; ++axis)
        for (int k = 1; k <= 2; ++k) {
            const int f = (axis + k) % 3, other = 3 - axis - f;  // f: the face's normal axis
            for (float face : {16.0f, 24.0f, 32.0f}) {
                if (face >= float(v.dims[f])) continue;
                for (float slope : {1e-7f, -1e-7f}) {
                    hso_camera c{};
                    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
                    const float length = 128.0f;
                    c.position[axis] = -10.0f;
                    c.target[axis] = c.position[axis] + length;
                    c.position[f] = face - 0.25f;  // rows at face - 8 .. face + 7.5: one row on it
                    c.target[f] = c.position[f] + slope * length;
                    c.position[other] = c.target[other] = 0.5f * float(v.dims[other]) - 0.25f;
                    c.up[f] = 1.0f;
                    c.view_height = 16.0f;
                    const std::string what = "along " + std::to_string(axis) + ", face " + std::to_string(f) + " = " +
                                             fmt(face) + ", slope " + fmt(slope);
                    check_scene(rig, "directions: 1e-7 off a face", what, desc_for(c, 0.5f), 32, 32);
                    if (face == 32.0f) {
                        // A bundle 2^-20 wide around the face: rays straddle it at float resolution.
                        c.position[f] = face;
                        c.target[f] = face + slope * length;
                        c.view_height = 16.0f * std::ldexp(1.0f, -20);
                        check_scene(rig, "directions: 1e-7 off a face", what + ", bundle 2^-20 wide",
                                    desc_for(c, 0.25f), 16, 16);
                    }
                }
            }
        }
}

// ==========================================================================================
// Geometry
// ==========================================================================================

TEST_CASE("geometry: rays tangent to the box, just outside it, through its edges and corners") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(ramp_table(0, 255, 0.6f));
    const double eps = std::ldexp(1.0, -20);
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        // One row and one column exactly on the lower faces u = -0.5 and w = -0.5 (pitch 1/2),
        // then the same shifted 2^-20 outside (those rays miss), then the upper faces.
        check_scene(rig, "geometry: tangent", "axis " + std::to_string(axis) + " on the lower faces",
                    desc_for(axis_view(v, axis, 1, 7.25, 7.25, 0.5, 16 * 2)), 32, 32);
        check_scene(rig, "geometry: tangent", "axis " + std::to_string(axis) + " 2^-20 outside the lower faces",
                    desc_for(axis_view(v, axis, 1, 7.25 - eps, 7.25 - eps, 0.5, 32)), 32, 32);
        check_scene(rig, "geometry: tangent", "axis " + std::to_string(axis) + " on the upper faces",
                    desc_for(axis_view(v, axis, -1, v.dims[u] - 8.25, v.dims[w] - 8.25, 0.5, 32)), 32, 32);
    }
    // Perspective rays through the box's corners and edge midpoints (odd images: the centre ray
    // is aimed exactly at the point).
    const double diag = box_diagonal(v);
    for (int corner = 0; corner < 8; ++corner) {
        double p[3], eye[3], up[3] = {0, 0, 1}, d[3];
        for (int a = 0; a < 3; ++a) {
            const bool hi = (corner >> a) & 1;
            p[a] = hi ? v.dims[a] - 0.5 : -0.5;
            d[a] = hi ? -1.0 : 1.0;  // into the box along its diagonal
        }
        d[0] *= 1.0;
        d[1] *= 0.8;
        d[2] *= 0.6;
        for (int a = 0; a < 3; ++a) eye[a] = p[a] - diag * d[a];
        check_scene(rig, "geometry: corners and edges", "perspective through corner " + std::to_string(corner),
                    desc_for(look(false, eye, p, up, 10.0), 0.5f), 17, 17);
        check_scene(rig, "geometry: corners and edges", "ortho through corner " + std::to_string(corner),
                    desc_for(look(true, eye, p, up, 4.0), 0.5f), 17, 17);
    }
    for (int edge = 0; edge < 12; edge += 3) {
        const int along = edge / 4, a1 = (along + 1) % 3, a2 = (along + 2) % 3;
        double p[3], eye[3], up[3] = {0, 0, 0};
        p[along] = 0.5 * (v.dims[along] - 1);
        p[a1] = (edge & 1) ? v.dims[a1] - 0.5 : -0.5;
        p[a2] = (edge & 2) ? v.dims[a2] - 0.5 : -0.5;
        up[along] = 1.0;
        for (int a = 0; a < 3; ++a) eye[a] = p[a];
        eye[a1] += (edge & 1) ? 30.0 : -30.0;
        eye[a2] += (edge & 2) ? 22.0 : -22.0;
        check_scene(rig, "geometry: corners and edges", "perspective through edge " + std::to_string(edge),
                    desc_for(look(false, eye, p, up, 20.0), 0.5f), 17, 17);
    }
}

TEST_CASE("geometry: camera inside the volume, inside an opaque region, on a face, edge or corner") {
    // The face volume plus a solid opaque ball around (20, 20, 12).
    Volume fv = face_volume();
    Volume v = make_volume(HSO_VOXEL_UINT8, fv.dims[0], fv.dims[1], fv.dims[2], [&](uint32_t x, uint32_t y, uint32_t z) {
        const int dx = int(x) - 20, dy = int(y) - 20, dz = int(z) - 12;
        return dx * dx + dy * dy + dz * dz <= 25 ? 250 : fv.get(x, y, z);
    });
    Rig rig(std::move(v));
    const Volume &vol = rig.volume;
    const double up_z[3] = {0, 0, 1}, up_y[3] = {0, 1, 0};
    struct Place {
        const char *what;
        double eye[3], target[3];
        const double *up;
        double fov;
    };
    const double hx = vol.dims[0] - 0.5, hy = vol.dims[1] - 0.5, hz = vol.dims[2] - 0.5;
    const Place places[] = {
        {"inside, centre", {27.5, 23.5, 19.5}, {50, 40, 30}, up_z, 90},
        {"inside, on a voxel", {10, 10, 10}, {40, 30, 5}, up_z, 120},
        {"inside, on an octant corner (32,32,32)", {32, 32, 32}, {0, 0, 0}, up_z, 90},
        {"inside, on an octant corner (16,16,16), wide", {16, 16, 16}, {50, 16, 16}, up_z, 170},
        {"inside, on a lone voxel", {8, 8, 8}, {30, 40, 20}, up_z, 60},
        {"inside the opaque ball", {20, 20, 12}, {40, 30, 30}, up_z, 90},
        {"inside the opaque ball, looking out along x", {20, 20, 12}, {60, 20, 12}, up_z, 30},
        {"on the lower x face looking in", {-0.5, 20, 17}, {30, 20, 17}, up_z, 90},
        {"on the lower x face looking out", {-0.5, 20, 17}, {-30, 20, 17}, up_z, 90},
        {"on the lower x face looking along it", {-0.5, 20, 17}, {-0.5, 60, 17}, up_z, 120},
        {"on the upper x face looking in", {hx, 20, 17}, {0, 25, 15}, up_z, 90},
        {"on the upper z face looking in", {20, 20, hz}, {20, 20, 0}, up_y, 90},
        {"on an edge", {-0.5, -0.5, 17}, {30, 30, 17}, up_z, 90},
        {"on a corner", {-0.5, -0.5, -0.5}, {28, 24, 20}, up_z, 90},
        {"on the far corner", {hx, hy, hz}, {0, 0, 0}, up_z, 60},
    };
    for (int tf = 0; tf < 2; ++tf) {
        rig.table(tf ? band_table(0, 255, 100, 255, 1.0f) : ramp_table(0, 255, 0.3f));
        for (const Place &p : places) {
            const std::string what = std::string(tf ? "iso " : "translucent ") + p.what;
            check_scene(rig, "geometry: camera inside / on the box", what,
                        desc_for(look(false, p.eye, p.target, p.up, p.fov), 0.5f, tf == 1), 24, 24);
            // Orthographic: the image plane through the eye; rays start on it (inside the box).
            check_scene(rig, "geometry: camera inside / on the box", "ortho " + what,
                        desc_for(look(true, p.eye, p.target, p.up, 24.0), 0.5f), 16, 16);
        }
    }
}

TEST_CASE("geometry: very far with a tiny field of view, absurdly far, very close with a wide one") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(band_table(0, 255, 100, 255, 0.9f));
    double c[3];
    centre_of(v, c);
    const double diag = box_diagonal(v);
    const double dirs[][3] = {{1, 0.3, 0.2}, {0, 0, -1}, {0.57735, 0.57735, 0.57735}, {1, 1, 0.001}};
    for (const auto &d : dirs) {
        const double up[3] = {d[2] != 0 && d[0] == 0 ? 1.0 : 0.0, 0, d[2] != 0 && d[0] == 0 ? 0.0 : 1.0};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const std::string name = fmt(d[0]) + "," + fmt(d[1]) + "," + fmt(d[2]);
        // 1e6 voxels away, the field of view framing the box; and absurd distances, where the
        // ray set-up must still give bounded rays (the box subtends ~nothing in float).
        // Between 1e15 and 1e18 a double's ulp at the eye is comparable to the box: the ray's
        // entry and exit distances, measured from the eye, lose the box between them.
        for (double distance : {1e6, 1e9, 1e12, 1e16, 1e17, 5e17, 2e18, 1e20, 1e30, 3e38}) {
            double eye[3];
            for (int a = 0; a < 3; ++a) eye[a] = c[a] + distance * d[a] / len;
            const double fov = 2.0 * std::atan(0.6 * diag / distance) * 180.0 / 3.14159265358979323846;
            const std::string what = name + " at " + fmt(distance);
            if (fov > 1e-30)
                check_scene(rig, "geometry: far", "perspective " + what + ", fov " + fmt(fov),
                            desc_for(look(false, eye, c, up, fov), 0.5f), 16, 16);
            check_scene(rig, "geometry: far", "perspective " + what + ", fov 30",
                        desc_for(look(false, eye, c, up, 30.0), 0.5f), 9, 9);
            check_scene(rig, "geometry: far", "ortho " + what, desc_for(look(true, eye, c, up, diag), 0.5f), 16, 16);
        }
    }
    // Very close, very wide: just outside the lower x face, at a corner, at an edge.
    const double up_z[3] = {0, 0, 1};
    const double near_face[3] = {-0.5 - 1e-3, 23.5, 19.5}, near_corner[3] = {-0.501, -0.501, -0.501};
    for (double fov : {150.0, 170.0, 179.0}) {
        check_scene(rig, "geometry: close and wide", "1e-3 from the x face, fov " + fmt(fov),
                    desc_for(look(false, near_face, c, up_z, fov), 0.5f), 24, 24);
        check_scene(rig, "geometry: close and wide", "1e-3 from a corner, fov " + fmt(fov),
                    desc_for(look(false, near_corner, c, up_z, fov), 0.5f), 24, 24);
    }
}

// ==========================================================================================
// Volumes
// ==========================================================================================

TEST_CASE("volumes: 1x1x1, 2x2x2, slabs, prime and non-power-of-two dims, anisotropic spacing") {
    struct Case {
        const char *what;
        uint32_t dims[3];
        float spacing[3];
        uint32_t levels;
    };
    const Case cases[] = {
        {"1x1x1", {1, 1, 1}, {1, 1, 1}, 0},
        {"2x2x2", {2, 2, 2}, {1, 1, 1}, 0},
        {"1x40x40 slab", {1, 40, 40}, {1, 1, 1}, 0},
        {"40x1x40 slab", {40, 1, 40}, {1, 1, 1}, 0},
        {"40x40x1 slab", {40, 40, 1}, {1, 1, 1}, 0},
        {"2x33x17", {2, 33, 17}, {1, 1, 1}, 0},
        {"257x3x129", {257, 3, 129}, {1, 1, 1}, 0},
        {"97x89x83", {97, 89, 83}, {1, 1, 1}, 0},
        {"31x37x41, 16 levels requested", {31, 37, 41}, {1, 1, 1}, 16},
        {"33x33x33, 1 level", {33, 33, 33}, {1, 1, 1}, 1},
        {"anisotropic 0.1:1:10", {40, 30, 8}, {0.1f, 1.0f, 10.0f}, 0},
        {"anisotropic 10:0.1:1", {8, 40, 30}, {10.0f, 0.1f, 1.0f}, 0},
        {"anisotropic 1:1:2.5 (CT-like)", {36, 30, 18}, {1.0f, 1.0f, 2.5f}, 0},
    };
    for (const Case &c : cases) {
        const std::string case_name = c.what;
        CAPTURE(case_name);
        Volume v = mixed_volume(HSO_VOXEL_UINT8, c.dims[0], c.dims[1], c.dims[2], 0, 255, 7);
        if (c.dims[0] * c.dims[1] * c.dims[2] <= 8)  // too small for the noise: give it values
            v = make_volume(HSO_VOXEL_UINT8, c.dims[0], c.dims[1], c.dims[2],
                            [](uint32_t x, uint32_t y, uint32_t z) { return int32_t(120 + 40 * x + 30 * y + 20 * z); });
        for (int a = 0; a < 3; ++a) v.spacing[a] = c.spacing[a];
        Rig rig(std::move(v), true, c.levels);
        rig.table(ramp_table(0, 255, 0.5f));
        run_scenes(rig, "volumes: shapes and spacing", std::string(c.what) + " translucent",
                   standard_scenes(rig.volume));
        rig.table(band_table(0, 255, 110, 255, 1.0f));
        run_scenes(rig, "volumes: shapes and spacing", std::string(c.what) + " iso", standard_scenes(rig.volume, 1.0f),
                   Expect{true});
    }
}

TEST_CASE("volumes: 65535 voxels long (16 octree levels), rays along the long axis") {
    struct Case {
        const char *what;
        uint32_t dims[3];
    };
    for (const Case &c : {Case{"65535x1x1", {65535, 1, 1}}, Case{"1x1x65535", {1, 1, 65535}},
                          Case{"4096x3x2", {4096, 3, 2}}}) {
        const std::string case_name = c.what;
        CAPTURE(case_name);
        // Sparse features: a lone voxel every 4099 voxels, a short dense run near the end.
        Volume v = make_volume(HSO_VOXEL_UINT8, c.dims[0], c.dims[1], c.dims[2], [](uint32_t x, uint32_t y, uint32_t z) {
            const uint32_t i = x + y + z;
            return int32_t(i % 4099 == 17 || (i > 4000 && i < 4010) ? 230 : 0);
        });
        Rig rig(std::move(v), true, 16);
        CHECK(rig.levels >= 12);
        rig.table(band_table(0, 255, 50, 255, 0.3f));
        const int axis = c.dims[0] > 1000 ? 0 : 2;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        for (int sign : {1, -1}) {
            const std::string what = std::string(c.what) + " along axis " + std::to_string(axis) + (sign > 0 ? "+" : "-");
            // 4 x 4 rays, pitch 1/2 around the thin axes' middle.
            check_scene(rig, "volumes: 65535 long", what,
                        desc_for(axis_view(rig.volume, axis, sign, 0.5 * (rig.volume.dims[u] - 1) - 0.25 + 0.0,
                                           0.5 * (rig.volume.dims[w] - 1) - 0.25, 0.5, 4),
                                 1.0f),
                        4, 4);
        }
        // Slightly oblique, perspective from beyond one end.
        double eye[3] = {0, 0, 0}, target[3] = {0, 0, 0}, up[3] = {0, 0, 0};
        eye[axis] = -50.0;
        target[axis] = c.dims[axis];
        target[u] = 0.5 * (c.dims[u] - 1) + 0.3;
        eye[u] = 0.5 * (c.dims[u] - 1) - 0.2;
        up[w] = 1.0;
        check_scene(rig, "volumes: 65535 long", std::string(c.what) + " oblique perspective",
                    desc_for(look(false, eye, target, up, 0.5), 2.0f), 3, 3);
    }
}

TEST_CASE("volumes: the largest dims the API accepts (memory query only)") {
    alignas(4) static const uint16_t voxel = 0;  // 4-byte aligned: float32 asks for it
    for (hso_voxel_type type : {HSO_VOXEL_UINT8, HSO_VOXEL_UINT16, HSO_VOXEL_INT16, HSO_VOXEL_FLOAT32})
        for (uint32_t dm = 0; dm < 2; ++dm)
            for (uint32_t levels : {0u, 16u}) {
                const uint32_t shapes[][3] = {{HSO_MAX_DIM, HSO_MAX_DIM, HSO_MAX_DIM},
                                              {HSO_MAX_DIM, 1, 1},
                                              {1, HSO_MAX_DIM, HSO_MAX_DIM},
                                              {HSO_MAX_DIM, HSO_MAX_DIM, 1}};
                for (const auto &dims : shapes) {
                    ++tally().scenes["volumes: largest dims (query)"];
                    CAPTURE(type);
                    CAPTURE(dm);
                    CAPTURE(levels);
                    CAPTURE(dims[0]);
                    CAPTURE(dims[1]);
                    CAPTURE(dims[2]);
                    hso_engine_desc d{};
                    d.volume.voxels = &voxel;
                    d.volume.type = type;
                    std::memcpy(d.volume.dims, dims, sizeof d.volume.dims);
                    d.build_distance_map = dm;
                    d.octree_levels = levels;
                    hso_memory_requirements req;
                    REQUIRE(hso_engine_memory_requirements(&d, &req) == HSO_OK);
                    const double cells = double(dims[0]) * dims[1] * dims[2];
                    // C has at least one node per 8 cells at the leaf level (2 bytes each), H fewer.
                    const double leaves = std::ceil(dims[0] / 2.0) * std::ceil(dims[1] / 2.0) * std::ceil(dims[2] / 2.0);
                    CHECK(double(req.octree_bytes) >= 2.0 * leaves);
                    CHECK(req.half_skewed_bytes <= req.octree_bytes);
                    CHECK(double(req.size) >= double(req.octree_bytes) + double(req.half_skewed_bytes));
                    if (dm) CHECK(double(req.distance_map_bytes) >= 3.0 * cells);
                    else CHECK(req.distance_map_bytes == 0);
                    CHECK(req.size % req.alignment == 0);
                    // One byte less than required is refused before anything is written.
                    alignas(64) static unsigned char small[4096];
                    std::memset(small, 0x3C, sizeof small);
                    hso_engine *e = reinterpret_cast<hso_engine *>(small);
                    CHECK(hso_engine_create(&d, small, sizeof small, &e) == HSO_ERROR_OUT_OF_MEMORY);
                    CHECK(e == nullptr);
                    bool untouched = true;
                    for (unsigned char b : small) untouched = untouched && b == 0x3C;
                    CHECK(untouched);
                }
            }
}

// ==========================================================================================
// Data
// ==========================================================================================

TEST_CASE("data: all zero and all maximum (uint8 255, uint16 65535, int16 32767)") {
    struct Case {
        const char *what;
        hso_voxel_type type;
        int32_t value;
        float lo, hi;  // the transfer function's window
    };
    const Case cases[] = {
        {"uint8 all 0", HSO_VOXEL_UINT8, 0, 0, 255},
        {"uint8 all 255", HSO_VOXEL_UINT8, 255, 0, 255},
        {"uint16 all 0", HSO_VOXEL_UINT16, 0, 0, 65535},
        {"uint16 all 65535", HSO_VOXEL_UINT16, 65535, 0, 65535},
        {"int16 all 32767", HSO_VOXEL_INT16, 32767, -32768, 32767},
        {"int16 all -32768", HSO_VOXEL_INT16, -32768, -32768, 32767},
    };
    for (const Case &c : cases) {
        const std::string case_name = c.what;
        CAPTURE(case_name);
        Rig rig(make_volume(c.type, 29, 24, 19, [&](uint32_t, uint32_t, uint32_t) { return c.value; }));
        const bool at_top = float(c.value) >= c.hi;
        // Visible at this value (fog), and a function that is zero exactly there.
        rig.table(table_from(c.lo, c.hi, at_top ? std::vector<float>{0, 0, 0.05f} : std::vector<float>{0.05f, 0, 0}));
        run_scenes(rig, "data: constant volumes", std::string(c.what) + " visible", standard_scenes(rig.volume, 0.5f, 16),
                   Expect{true});
        rig.table(table_from(c.lo, c.hi, at_top ? std::vector<float>{0.5f, 0.5f, 0} : std::vector<float>{0, 0.5f, 0.5f}));
        Expect blank;  // (the octrees may still sample: the bins next to a non-zero entry count)
        blank.blank = true;
        run_scenes(rig, "data: constant volumes", std::string(c.what) + " invisible",
                   standard_scenes(rig.volume, 0.5f, 16), blank);
    }
}

// float32 constants (hso.h, FLOAT VOXELS): a NaN volume classifies as the first entry, and so do
// +inf and -inf volumes (every blend of two infinities is inf - inf = NaN); finite constants
// at the float range's ends. Visible under a function that shows that entry, blank under one
// that is zero exactly there, in every method.
TEST_CASE("data: float32 constant volumes: NaN, +inf, -inf, -3e38, 3e38, a subnormal") {
    struct Case {
        const char *what;
        float value;
        bool low_end;  // classified at the first entry (else the last)
        float lo, hi;
    };
    const Case cases[] = {
        {"float32 all NaN", NAN, true, 0, 1},
        {"float32 all +inf", INFINITY, true, 0, 1},
        {"float32 all -inf", -INFINITY, true, 0, 1},
        {"float32 all -3e38", -3e38f, true, -1, 1},
        {"float32 all 3e38", 3e38f, false, -1, 1},
        {"float32 all subnormal 1e-40", 1e-40f, true, 1e-30f, 2e-30f},
    };
    for (const Case &c : cases) {
        const std::string case_name = c.what;
        CAPTURE(case_name);
        Rig rig(make_float_volume(29, 24, 19, [&](uint32_t, uint32_t, uint32_t) { return c.value; }));
        rig.table(table_from(c.lo, c.hi, c.low_end ? std::vector<float>{0.05f, 0, 0} : std::vector<float>{0, 0, 0.05f}));
        run_scenes(rig, "data: float32 constant volumes", std::string(c.what) + " visible",
                   standard_scenes(rig.volume, 0.5f, 16), Expect{true});
        rig.table(table_from(c.lo, c.hi, c.low_end ? std::vector<float>{0, 0.5f, 0.5f} : std::vector<float>{0.5f, 0.5f, 0}));
        Expect blank;
        blank.blank = true;
        run_scenes(rig, "data: float32 constant volumes", std::string(c.what) + " invisible",
                   standard_scenes(rig.volume, 0.5f, 16), blank);
    }
}

TEST_CASE("data: one non-zero voxel in an empty 96^3 volume, at node corners, appears in every method") {
    // (64, 64, 64) is a corner of level-6 octants (and of every level below), (63, 63, 63) the
    // last voxel before it, (32, 64, 80) a level-5 and half-skewed level-6 corner.
    const uint32_t spots[][3] = {{64, 64, 64}, {63, 63, 63}, {32, 64, 80}, {95, 95, 95}, {0, 0, 0}, {16, 8, 4}};
    for (const auto &s : spots) {
        const std::string at = std::to_string(s[0]) + "," + std::to_string(s[1]) + "," + std::to_string(s[2]);
        CAPTURE(at);
        Rig rig(make_volume(HSO_VOXEL_UINT8, 96, 96, 96,
                            [&](uint32_t x, uint32_t y, uint32_t z) { return x == s[0] && y == s[1] && z == s[2] ? 255 : 0; }));
        Expect visible;
        visible.visible = true;
        const double p[3] = {double(s[0]), double(s[1]), double(s[2])};
        for (int tf = 0; tf < 2; ++tf) {
            // An isosurface-like band (the voxel's surroundings down to 30/255) and a ramp.
            rig.table(tf ? band_table(0, 255, 30, 255, 1.0f) : ramp_table(0, 255, 0.9f));
            const std::string name = at + (tf ? " band" : " ramp");
            for (int axis = 0; axis < 3; ++axis) {
                const int u = (axis + 1) % 3, w = (axis + 2) % 3;
                // 16 x 16 rays, pitch 1/4, centred on the voxel: origins on its cell faces too.
                check_scene(rig, "data: lone voxel", name + " axis " + std::to_string(axis),
                            desc_for(axis_view(rig.volume, axis, axis == 2 ? -1 : 1, p[u] - 0.125, p[w] - 0.125, 0.25,
                                               16),
                                     0.5f),
                            16, 16, visible);
            }
            const double eye[3] = {p[0] - 90, p[1] - 70, p[2] - 50}, up[3] = {0, 0, 1};
            check_scene(rig, "data: lone voxel", name + " oblique perspective",
                        desc_for(look(false, eye, p, up, 2.5), 0.25f, tf == 1), 16, 16, visible);
            const double eye2[3] = {p[0] + 40, p[1] - 100, p[2] + 60};
            check_scene(rig, "data: lone voxel", name + " oblique ortho",
                        desc_for(look(true, eye2, p, up, 4.0), 0.5f), 16, 16, visible);
        }
    }
}

TEST_CASE("data: checkerboard (the paper's worst case), salt noise, negative int16, high uint16") {
    {
        Rig rig(make_volume(HSO_VOXEL_UINT8, 40, 36, 33,
                            [](uint32_t x, uint32_t y, uint32_t z) { return ((x + y + z) & 1) ? 255 : 0; }));
        rig.table(band_table(0, 255, 250, 255, 0.05f));  // only within ~0.02 of the 255 voxels
        run_scenes(rig, "data: checkerboard", "thin band", standard_scenes(rig.volume, 0.5f, 16));
        rig.table(band_table(0, 255, 140, 255, 0.3f));
        run_scenes(rig, "data: checkerboard", "band", standard_scenes(rig.volume, 0.5f, 16), Expect{true});
        rig.table(ramp_table(0, 255, 0.2f));
        run_scenes(rig, "data: checkerboard", "ramp", standard_scenes(rig.volume, 1.0f, 16), Expect{true});
    }
    {
        Rig rig(make_volume(HSO_VOXEL_UINT8, 48, 48, 48, [](uint32_t x, uint32_t y, uint32_t z) {
            return (hash3(x, y, z, 99) % 100) == 0 ? 255 : 0;  // 1% salt
        }));
        rig.table(band_table(0, 255, 128, 255, 1.0f));
        run_scenes(rig, "data: salt noise", "iso", standard_scenes(rig.volume, 0.5f, 24), Expect{true});
        rig.table(ramp_table(0, 255, 0.7f));
        run_scenes(rig, "data: salt noise", "ramp", standard_scenes(rig.volume, 0.25f, 16), Expect{true});
    }
    {
        // int16 all negative: -32768 .. -1000, structure in the middle.
        Rig rig(mixed_volume(HSO_VOXEL_INT16, 37, 31, 29, -32768, -1000, 3));
        rig.table(band_table(-32768, 0, -20000, -1000, 0.6f));
        run_scenes(rig, "data: int16 negative", "band", standard_scenes(rig.volume, 0.5f, 16), Expect{true});
        rig.table(ramp_table(-32768, -1000, 0.5f));
        run_scenes(rig, "data: int16 negative", "ramp", standard_scenes(rig.volume, 0.5f, 16), Expect{true});
        // HU-like: air -1024, tissue around 40, bone 1000+.
        Rig hu(make_volume(HSO_VOXEL_INT16, 33, 30, 27, [](uint32_t x, uint32_t y, uint32_t z) {
            const int dx = int(x) - 16, dy = int(y) - 15, dz = int(z) - 13;
            const int r2 = dx * dx + dy * dy + dz * dz;
            return r2 < 25 ? 1200 : (r2 < 121 ? 40 + int(hash3(x, y, z, 5) % 30) : -1024);
        }));
        hu.table(band_table(-1024, 3071, 300, 3071, 1.0f));
        run_scenes(hu, "data: int16 negative", "HU bone", standard_scenes(hu.volume, 0.5f, 16), Expect{true});
        hu.table(band_table(-1024, 3071, -100, 100, 0.2f));
        run_scenes(hu, "data: int16 negative", "HU soft tissue", standard_scenes(hu.volume, 0.5f, 16), Expect{true});
    }
    {
        Rig rig(mixed_volume(HSO_VOXEL_UINT16, 35, 30, 26, 64000, 65535, 4));
        rig.table(band_table(0, 65535, 64800, 65535, 0.8f));
        run_scenes(rig, "data: uint16 near the top", "band", standard_scenes(rig.volume, 0.5f, 16), Expect{true});
    }
}

// ==========================================================================================
// Projections and clipping
// ==========================================================================================

namespace {

// The standard scenes with a projection (their shading dropped: a projection refuses it).
std::vector<Scene> projected(std::vector<Scene> scenes, hso_mode mode) {
    for (Scene &s : scenes) {
        s.rd.mode = mode;
        s.rd.shading = HSO_SHADING_NONE;
    }
    return scenes;
}

}  // namespace

TEST_CASE("projections: constant, checkerboard, lone-voxel and full-range data; windows beside the data") {
    struct Case {
        const char *what;
        Volume volume;
        float lo, hi;
    };
    const Case cases[] = {
        {"uint8 all 0", make_volume(HSO_VOXEL_UINT8, 21, 18, 15, [](uint32_t, uint32_t, uint32_t) { return 0; }), 0, 255},
        {"uint16 all 65535", make_volume(HSO_VOXEL_UINT16, 21, 18, 15, [](uint32_t, uint32_t, uint32_t) { return 65535; }), 0, 65535},
        {"checkerboard", make_volume(HSO_VOXEL_UINT8, 24, 20, 18,
                                     [](uint32_t x, uint32_t y, uint32_t z) { return ((x + y + z) & 1) ? 255 : 0; }), 0, 255},
        {"lone voxel", make_volume(HSO_VOXEL_UINT8, 64, 64, 64,
                                   [](uint32_t x, uint32_t y, uint32_t z) { return x == 32 && y == 32 && z == 32 ? 255 : 0; }), 0, 255},
        {"int16 full range", mixed_volume(HSO_VOXEL_INT16, 29, 23, 19, -32768, 32767, 7), -32768, 32767},
        {"uint16 near the top", mixed_volume(HSO_VOXEL_UINT16, 27, 22, 19, 64000, 65535, 4), 0, 65535},
        {"float32 with NaN, +inf and -inf voxels", make_float_volume(25, 21, 17, [](uint32_t x, uint32_t y, uint32_t z) -> float {
             const uint32_t h = hash3(x, y, z, 13);
             if (h % 29 == 0) return NAN;
             if (h % 31 == 0) return (h & 1) ? INFINITY : -INFINITY;
             return float(h % 1000) * 0.01f - 3.0f;
         }), -3.0f, 7.0f},
    };
    for (const Case &c : cases) {
        Rig rig(c.volume);
        const float span = c.hi - c.lo;
        struct Window {
            const char *what;
            float lo, hi;
        };
        // The data's own window, a narrow one inside it, and windows wholly below and above it.
        for (const Window &w : {Window{"window = range", c.lo, c.hi}, Window{"narrow window", c.lo + 0.4f * span, c.lo + 0.45f * span},
                                Window{"window below", c.lo - 2.0f * span, c.lo - span}, Window{"window above", c.hi + span, c.hi + 2.0f * span}}) {
            rig.table(ramp_table(w.lo, w.hi, 1.0f));
            for (hso_mode mode : {HSO_MODE_MIP, HSO_MODE_MINIP})
                run_scenes(rig, "projections", std::string(c.what) + " | " + w.what + (mode == HSO_MODE_MIP ? " | MIP" : " | MinIP"),
                           projected(standard_scenes(rig.volume, 0.5f, 12), mode));
        }
    }
}

TEST_CASE("clipping: far cameras, planes almost along the rays, huge and tiny coefficients, one-voxel crops") {
    Rig rig(face_volume());
    const Volume &v = rig.volume;
    rig.table(band_table(0, 255, 100, 255, 0.9f));
    double c[3];
    centre_of(v, c);
    const double diag = box_diagonal(v);
    const auto clipped = [&](hso_render_desc rd, std::initializer_list<std::array<float, 4>> planes) {
        rd.clip_plane_count = 0;
        for (const auto &p : planes) {
            for (int k = 0; k < 4; ++k) rd.clip_planes[rd.clip_plane_count][k] = p[k];
            ++rd.clip_plane_count;
        }
        return rd;
    };
    const float mid_x = float(c[0]);
    // Far cameras (the entry is far from the eye) with a plane through the middle.
    for (double distance : {1e6, 1e12, 1e17, 1e30}) {
        const double eye[3] = {c[0] + 0.3 * distance, c[1] + 0.2 * distance, c[2] + distance}, up[3] = {0, 1, 0};
        const std::string at = fmt(distance);
        check_scene(rig, "clipping", "far ortho at " + at + ", plane x >= mid",
                    clipped(desc_for(look(true, eye, c, up, diag), 0.5f), {{1, 0, 0, -mid_x}}), 12, 12);
        check_scene(rig, "clipping", "far perspective at " + at + ", plane x >= mid, MIP",
                    [&] {
                        hso_render_desc rd = clipped(desc_for(look(false, eye, c, up, 30.0), 0.5f), {{1, 0, 0, -mid_x}});
                        rd.mode = HSO_MODE_MIP;
                        return rd;
                    }(),
                    9, 9);
    }
    // Planes whose normal is almost perpendicular to the rays (the crossing is far away or
    // behind), on octant faces, and with coefficients near the float range's ends.
    const hso_render_desc along_z = desc_for(axis_view(v, 2, 1, 7.5 * 4, 7.5 * 4, 4, 16), 0.5f);
    for (float tilt : {0.0f, 1e-30f, 1e-7f, -1e-7f, 1e-3f})
        check_scene(rig, "clipping", "plane along the rays, tilt " + fmt(tilt),
                    clipped(along_z, {{1, 0, tilt, -32.0f}}), 16, 16);
    for (float scale : {1e-30f, 1e-10f, 1e10f, 1e30f})
        check_scene(rig, "clipping", "planes scaled by " + fmt(scale),
                    clipped(desc_for(orbit(v, 33, 21, 1.4, false), 0.5f),
                            {{0.3f * scale, scale, -0.2f * scale, -20.0f * scale}, {-scale, 0, 0, 50.0f * scale}}), 12, 12);
    check_scene(rig, "clipping", "six planes around the centre",
                clipped(desc_for(orbit(v, 200, -40, 1.2, true), 0.5f),
                        {{1, 0, 0, -20}, {-1, 0, 0, 40}, {0, 1, 0, -10}, {0, -1, 0, 40}, {0, 0, 1, -5}, {0, 0, -1, 30}}), 16, 16);
    // One-voxel crop boxes (on a lone voxel, on a face voxel, on the last corner) and a crop on
    // the volume's whole extent, each from inside and from outside.
    const uint32_t boxes[][6] = {{8, 8, 8, 8, 8, 8}, {32, 32, 20, 20, 10, 10}, {55, 55, 47, 47, 39, 39}, {0, 55, 0, 47, 0, 39}};
    for (const auto &b : boxes)
        for (int inside = 0; inside < 2; ++inside) {
            hso_render_desc rd = desc_for(inside ? orbit(v, 300, 30, 0.1, false, 120) : orbit(v, 33, 21, 1.4, false), 0.25f);
            rd.crop = 1;
            std::copy(b, b + 6, rd.crop_box);
            check_scene(rig, "clipping", std::string("crop ") + fmt(b[0]) + "," + fmt(b[2]) + "," + fmt(b[4]) +
                                             (inside ? " from inside" : ""), rd, 12, 12);
        }
}

// ==========================================================================================
// Orientation
// ==========================================================================================

namespace {

// The scenes' cameras moved with the volume: world = origin + D * frame (the default camera,
// all zero, stays: it frames the volume wherever it is).
std::vector<Scene> placed(std::vector<Scene> scenes, const float d[9], const float origin[3]) {
    for (Scene &s : scenes) {
        hso_camera &c = s.rd.camera;
        const bool is_default = std::all_of(c.position, c.position + 3, [](float x) { return x == 0.0f; }) &&
                                std::all_of(c.target, c.target + 3, [](float x) { return x == 0.0f; }) &&
                                std::all_of(c.up, c.up + 3, [](float x) { return x == 0.0f; });
        if (is_default) continue;
        float p[3], t[3], u[3];
        for (int r = 0; r < 3; ++r) {
            double dp = origin[r], dt = origin[r], du = 0.0;
            for (int k = 0; k < 3; ++k) {
                dp += double(d[3 * r + k]) * c.position[k];
                dt += double(d[3 * r + k]) * c.target[k];
                du += double(d[3 * r + k]) * c.up[k];
            }
            p[r] = float(dp), t[r] = float(dt), u[r] = float(du);
        }
        std::copy(p, p + 3, c.position);
        std::copy(t, t + 3, c.target);
        std::copy(u, u + 3, c.up);
    }
    return scenes;
}

}  // namespace

// (Further away the scenes' cameras, in float, stop being cameras: an eye 8 units from its target
// 1e7 from the world origin is "degenerate" by hso_render's relative test, 1e-6 of the size.)
TEST_CASE("orientation: rotated and reflected volumes, origins up to 1e6 away") {
    // 30 degrees about (1, 2, 2) / 3, and 90 degrees about z composed with an x reflection.
    const double a = 30.0 * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
    const double u[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
    float rotation[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double r = (i == j ? c : 0.0) + (1.0 - c) * u[i] * u[j];
            const int k = 3 - i - j;  // the third axis when i != j
            if (i != j) r += ((j == (i + 1) % 3) ? -s : s) * u[k];
            rotation[3 * i + j] = float(r);
        }
    const float reflected_turn[9] = {0, -1, 0, -1, 0, 0, 0, 0, 1};
    const float x_flip[9] = {-1, 0, 0, 0, 1, 0, 0, 0, 1};
    struct Placement {
        const char *what;
        const float *direction;
        float origin[3];
    };
    const Placement placements[] = {
        {"rotated", rotation, {0, 0, 0}},
        {"x reflected about the far face", x_flip, {55, 0, 0}},
        {"turned and reflected, origin 1e3 away", reflected_turn, {-1000, 2000, 500}},
        {"rotated, origin 1e6 away", rotation, {1e6f, -1e6f, 3e5f}},
    };
    for (const Placement &p : placements) {
        Rig rig(face_volume(), true, 0, p.direction, p.origin);
        rig.table(band_table(0, 255, 100, 255, 0.9f));
        Expect x;
        x.visible = true;
        run_scenes(rig, "orientation", p.what, placed(standard_scenes(rig.volume, 0.5f, 12), p.direction, p.origin), x);
    }
}

// ==========================================================================================
// Transfer functions
// ==========================================================================================

TEST_CASE("transfer functions: transparent, opaque, one entry, 1e-6, exactly 1, sub-voxel windows") {
    for (int which = 0; which < 2; ++which) {
        const bool wide = which == 1;  // uint16 copy of the face volume, values x 257
        Rig rig(wide ? face_volume(HSO_VOXEL_UINT16, 200 * 257) : face_volume());
        const float top = wide ? 65535.0f : 255.0f, k = wide ? 257.0f : 1.0f;
        const std::string type = wide ? "uint16 " : "uint8 ";
        struct Tf {
            const char *what;
            Table table;
            Expect expect;
            float termination;
        };
        Expect transparent;
        transparent.blank = true;
        transparent.accel_samples_zero = true;
        Expect opaque;
        opaque.visible = true;
        opaque.one_sample_per_ray = true;
        const Expect visible{true};
        std::vector<float> alternating(4096);
        for (size_t i = 0; i < alternating.size(); ++i) alternating[i] = (hash3(uint32_t(i), 0, 0, 3) & 3) == 0 ? 0.4f : 0.0f;
        const std::vector<Tf> tfs = {
            {"fully transparent", table_from(0, top, std::vector<float>(256, 0.0f)), transparent, 0.0f},
            {"fully opaque (one entry, alpha 1)", constant_table(0.3f, 0.6f, 0.9f, 1.0f), opaque, 0.0f},
            {"fully opaque over a window, alpha 1 everywhere", table_from(10 * k, 20 * k, {1, 1}), opaque, 1.0f},
            {"single non-zero entry of 256 (thin iso band at 200)", single_entry(0, top, 256, 200, 1.0f), visible, 0.0f},
            {"single non-zero entry of 4096 (a band 0.12 values wide)", single_entry(0, top, 4096, 1600, 0.9f), Expect{},
             0.0f},
            {"tiny opacities 1e-6, no termination", table_from(0, top, {0, 1e-6f, 1e-6f}), visible, 1.0f},
            {"opacity exactly 1 in a band", band_table(0, top, 150 * k, 210 * k, 1.0f), visible, 1.0f},
            {"window [199.4, 199.6] * k narrower than one value, peak in the middle",
             table_from(199.4f * k, 199.6f * k, {0, 1, 0}), Expect{}, 0.0f},
            {"window [119.25, 119.75] * k, a ramp", table_from(119.25f * k, 119.75f * k, {0, 0.9f}), visible, 0.0f},
            {"window [0.1, 0.2] * k near the background", table_from(0.1f * k, 0.2f * k, {0, 0.5f, 0}), Expect{}, 0.0f},
            {"window just below the plane value", table_from(200 * k - 0.75f, 200 * k - 0.5f, {0, 1}), visible, 0.0f},
            {"single entry, alpha 0.3 (constant fog)", constant_table(1, 1, 1, 0.3f), visible, 0.0f},
            {"4096 entries, alternating zero and non-zero", table_from(0, top, alternating), visible, 0.0f},
        };
        for (const Tf &tf : tfs) {
            const std::string tf_name = tf.what;
            CAPTURE(tf_name);
            rig.table(tf.table);
            std::vector<Scene> scenes = standard_scenes(rig.volume, 0.5f, 16);
            scenes.push_back({"axis 0 ortho on faces", desc_for(axis_view(rig.volume, 0, 1, 7.25, 7.25, 0.5, 32)), 32, 32});
            for (Scene &s : scenes) s.rd.termination_opacity = tf.termination;
            run_scenes(rig, "transfer functions", type + tf.what, scenes, tf.expect);
        }
    }
}

// ==========================================================================================
// Steps
// ==========================================================================================

TEST_CASE("steps: 1/1024, 0.01, 0.1, 1, 4, 8 and 64 voxels") {
    Rig rig(mixed_volume(HSO_VOXEL_UINT8, 24, 21, 19, 0, 255, 11));
    for (float step : {1.0f / 1024.0f, 0.01f, 0.1f, 1.0f, 4.0f, 8.0f, 64.0f}) {
        CAPTURE(step);
        // Fewer rays for the finest steps (each has up to ~40 / step lattice points).
        const uint32_t n = step < 0.005f ? 4 : (step < 0.05f ? 8 : 20);
        for (int tf = 0; tf < 2; ++tf) {
            rig.table(tf ? band_table(0, 255, 120, 255, 1.0f) : ramp_table(0, 255, 0.6f));
            const std::string what = "step " + fmt(step) + (tf ? " iso" : " ramp");
            check_scene(rig, "steps", what + " oblique", desc_for(orbit(rig.volume, 41, 17, 1.5, false), step, tf == 1), n, n);
            check_scene(rig, "steps", what + " axis ortho on faces",
                        desc_for(axis_view(rig.volume, 1, 1, 7.25, 7.25, 1.0, 16), step), n < 16 ? 8 : 16,
                        n < 16 ? 8 : 16);
            check_scene(rig, "steps", what + " inside", desc_for(orbit(rig.volume, 100, -20, 0.2, false, 100), step), n, n);
        }
    }
}

// ==========================================================================================

TEST_CASE("tally of the hard cases run") {
    uint64_t scenes = 0, renders = 0;
    for (const auto &kv : tally().scenes) {
        scenes += kv.second;
        renders += tally().renders[kv.first];
        MESSAGE(kv.first << ": " << kv.second << " scenes, " << tally().renders[kv.first] << " renders");
    }
    MESSAGE("total: " << scenes << " scenes, " << renders << " renders");
    CHECK(scenes > 0);
}
