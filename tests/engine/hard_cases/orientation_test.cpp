// Hard cases (issue 5), placement in the world: rotated and reflected volumes, origins up to
// 1e6 away.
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
