// Hard cases (issue 5), ray directions: exactly along the axes, face and space diagonals,
// components +0, -0, denormal, 1e-12 and 1e-7 off an octant face; orthographic origins exactly on
// octant faces, edges and corners at every level. Every scene as hard_case_check.h checks it.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hard_case_scenes.h"

using namespace hso_hard;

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
