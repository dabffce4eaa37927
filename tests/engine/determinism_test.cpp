// Images are bit-identical for any worker count: every pixel is computed by the same code from
// the same inputs, whichever worker takes its tile.
#include <doctest/doctest.h>

#include "support/test_support.h"

using namespace hso_test;

TEST_CASE("1, 2 and 3 workers give bit-identical RGBA32F and RGBA8 images and counters") {
    const Volume v = make_volume(HSO_VOXEL_UINT16, 61, 47, 53, [](uint32_t x, uint32_t y, uint32_t z) {
        const int32_t dx = int32_t(x) - 30, dy = int32_t(y) - 23, dz = int32_t(z) - 26;
        return 40000 - 30 * (dx * dx + dy * dy + dz * dz) + int32_t((x * 7 + y * 13 + z * 29) % 97) * 20;
    });
    std::vector<float> ref_f;
    std::vector<uint8_t> ref_u;
    hso_render_stats ref_stats{};
    for (uint32_t workers = 1; workers <= 3; ++workers) {
        CAPTURE(workers);
        Engine e(engine_desc(v, workers, true));
        REQUIRE(e.status() == HSO_OK);
        set_table(e, band_table(0, 40000, 20000, 36000, 0.2f));
        for (hso_accelerator a : {HSO_ACCEL_NONE, HSO_ACCEL_HALF_SKEWED, HSO_ACCEL_DISTANCE_MAP}) {
            CAPTURE(a);
            hso_render_desc rd{};
            rd.camera = orbit(v, 35, 25, 1.3, false);
            rd.accelerator = a;
            rd.shading = HSO_SHADING_PHONG;
            hso_render_stats stats;
            const std::vector<float> f = render_f32(e, rd, 97, 61, &stats);
            const std::vector<uint8_t> u = render_u8(e, rd, 97, 61);
            if (workers == 1 && a == HSO_ACCEL_NONE) {
                ref_f = f;
                ref_u = u;
            }
            CHECK(same_bits(f, ref_f));
            CHECK(u == ref_u);
            if (a == HSO_ACCEL_HALF_SKEWED) {
                if (workers == 1) ref_stats = stats;
                CHECK(stats.samples == ref_stats.samples);
                CHECK(stats.node_visits == ref_stats.node_visits);
                CHECK(stats.level_shifts_down == ref_stats.level_shifts_down);
                CHECK(stats.leaps == ref_stats.leaps);
            }
        }
    }
}
