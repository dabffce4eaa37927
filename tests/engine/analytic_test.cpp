// Closed-form checks: a homogeneous slab has Beer-Lambert opacity 1 - (1 - a)^L for a path of
// L reference voxels through it, and the rendered value converges to it as the step shrinks.
#include <doctest/doctest.h>

#include <cmath>

#include "support/test_support.h"

using namespace hso_test;

namespace {

// Opacity of the centre pixel of an orthographic view along `dir` through a constant volume.
float slab_alpha(const Volume &v, const float dir[3], float step, float a) {
    Engine e(engine_desc(v));
    REQUIRE(e.status() == HSO_OK);
    set_table(e, constant_table(1, 1, 1, a));
    hso_render_desc rd{};
    rd.step = step;
    rd.termination_opacity = 1.0f;
    rd.accelerator = HSO_ACCEL_NONE;
    hso_camera &c = rd.camera;
    c.projection = HSO_PROJECTION_ORTHOGRAPHIC;
    for (int i = 0; i < 3; ++i) {
        c.target[i] = 0.5f * (v.dims[i] - 1) * v.spacing[i];
        c.position[i] = c.target[i] - 1000.0f * dir[i];
    }
    c.up[0] = dir[1] == 0 && dir[2] == 0 ? 0.0f : 1.0f;
    c.up[1] = dir[1] == 0 && dir[2] == 0 ? 1.0f : 0.0f;
    c.view_height = 0.5f;
    const std::vector<float> px = render_f32(e, rd, 3, 3);
    return px[(1 * 3 + 1) * 4 + 3];
}

}  // namespace

TEST_CASE("a constant slab matches Beer-Lambert, with an error that shrinks with the step") {
    struct Case {
        const char *what;
        uint32_t dims[3];
        float spacing[3];
        float dir[3];
        double path;  // exact path length through the box, in reference voxels
    };
    // Box [-0.5, n - 0.5] x spacing. Along x through 40 voxels; obliquely through a 16-voxel
    // slab (path 16 |d| / |d_x| when the ray leaves through the x faces); anisotropic x spacing 2.
    const double oblique = 16.0 * std::sqrt(1.0 + 0.3 * 0.3 + 0.2 * 0.2);
    const std::vector<Case> cases = {
        {"axis", {40, 8, 8}, {1, 1, 1}, {1, 0, 0}, 40.0},
        {"oblique", {16, 64, 64}, {1, 1, 1}, {1, 0.3f, 0.2f}, oblique},
        {"anisotropic", {20, 8, 8}, {2, 1, 1}, {1, 0, 0}, 40.0},
    };
    const float a = 0.05f;
    for (const Case &c : cases) {
        CAPTURE(c.what);
        Volume v = make_volume(HSO_VOXEL_UINT8, c.dims[0], c.dims[1], c.dims[2],
                               [](uint32_t, uint32_t, uint32_t) { return 128; });
        for (int i = 0; i < 3; ++i) v.spacing[i] = c.spacing[i];
        float d[3];
        const double len = std::sqrt(double(c.dir[0]) * c.dir[0] + c.dir[1] * c.dir[1] + c.dir[2] * c.dir[2]);
        for (int i = 0; i < 3; ++i) d[i] = float(c.dir[i] / len);
        const double exact = 1.0 - std::pow(1.0 - a, c.path);
        double previous_error = 1.0;
        for (float step : {2.0f, 1.0f, 0.5f, 0.25f, 0.125f}) {
            CAPTURE(step);
            const double error = std::fabs(slab_alpha(v, d, step, a) - exact);
            // Sampling covers the path to within one step: |dA| <= step * -ln(1 - a) * (1 - A).
            const double bound = step * -std::log(1.0 - a) * (1.0 - exact) * 1.05 + 1e-5;
            CHECK(error <= bound);
            CHECK(error <= previous_error + 1e-6);
            previous_error = error;
        }
        CHECK(previous_error < 3e-3);
    }
}
