// Hard cases (issue 5), data: all zero, all maximum, float constants (NaN, inf, -3e38, a
// subnormal), a lone voxel at node corners in an empty 96^3, checkerboard, salt noise, negative
// int16, high uint16.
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
