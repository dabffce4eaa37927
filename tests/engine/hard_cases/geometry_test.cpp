// Hard cases (issue 5), geometry: rays tangent to the box, through its edges and corners; the
// camera inside, inside an opaque region, on a face, edge or corner; very far with a tiny field of
// view, absurdly far, very close with a wide one.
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
