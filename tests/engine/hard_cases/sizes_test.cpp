// Hard cases (issue 5), volume sizes: 1^3, 2^3, slabs, prime and non-power-of-two dims,
// anisotropic spacing, 65535-long volumes, the largest dims (as a memory query).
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
