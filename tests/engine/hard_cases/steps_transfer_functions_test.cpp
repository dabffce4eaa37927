// Hard cases (issue 5), transfer functions (transparent, opaque, one entry, 1e-6, exactly 1,
// windows narrower than one voxel value) and steps 1/1024 .. 64.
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
