// Hard cases (issue 5), MIP / MinIP and clipping: constant, checkerboard, lone-voxel and
// full-range data, windows beside the data; far cameras, planes almost along the rays, huge and
// tiny coefficients, one-voxel crops.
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
