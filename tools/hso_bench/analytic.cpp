// The analytic case: a homogeneous volume, whose opacity along a ray of L reference voxels is
// Beer-Lambert's 1 - (1 - a)^L exactly (as in tests/engine/analytic_test.cpp). The rendered opacity
// of the centre pixel of an orthographic view, per step, against that.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "common/core/engine_session.h"
#include "common/core/transfer_function_file.h"
#include "experiments.h"
#include "methods.h"

namespace hso_bench {
namespace {

struct SlabCase {
    const char *what;
    uint32_t dims[3];
    float spacing[3];
    double dir[3];
    double path;   // exact path length through the box, in reference voxels
};

hso_tools::VolumeFile constant_volume(const SlabCase &c) {
    hso_tools::VolumeFile v;
    v.name = std::string("slab-") + c.what;
    v.type = HSO_VOXEL_UINT8;
    for (int a = 0; a < 3; ++a) v.dims[a] = c.dims[a], v.spacing[a] = c.spacing[a];
    v.storage.assign((v.voxel_count() + 1) / 2, uint16_t(128 | 128 << 8));
    return v;
}

// Opacity of the centre pixel looking along dir (unit) through the volume's centre.
float centre_alpha(hso_engine *engine, const SlabCase &c, const double dir[3], float step, Method m) {
    hso_render_desc rd{};
    rd.step = step;
    rd.termination_opacity = 1.0f;
    hso_camera &cam = rd.camera;
    cam.projection = HSO_PROJECTION_ORTHOGRAPHIC;
    for (int i = 0; i < 3; ++i) {
        cam.target[i] = 0.5f * float(c.dims[i] - 1) * c.spacing[i];
        cam.position[i] = cam.target[i] - 1000.0f * float(dir[i]);
    }
    const bool along_x = dir[1] == 0 && dir[2] == 0;
    cam.up[0] = along_x ? 0.0f : 1.0f;
    cam.up[1] = along_x ? 1.0f : 0.0f;
    cam.view_height = 0.5f;
    float px[3 * 3 * 4];
    hso_image im{};
    im.pixels = px;
    im.width = im.height = 3;
    im.format = HSO_FORMAT_RGBA32F;
    const hso_render_desc d = with_method(rd, m);
    hso_tools::check(hso_render(engine, &d, &im, nullptr), "analytic render");
    return px[(1 * 3 + 1) * 4 + 3];
}

}  // namespace

void run_analytic(const BenchOptions &o, Report &report, Findings &findings) {
    std::fprintf(stderr, "analytic\n");
    const double oblique = 16.0 * std::sqrt(1.0 + 0.3 * 0.3 + 0.2 * 0.2);
    const SlabCase cases[] = {
        {"axis", {40, 8, 8}, {1, 1, 1}, {1, 0, 0}, 40.0},
        {"oblique", {16, 64, 64}, {1, 1, 1}, {1, 0.3, 0.2}, oblique},
        {"anisotropic", {20, 8, 8}, {2, 1, 1}, {1, 0, 0}, 40.0},
    };
    const double a = 0.05;
    std::vector<double> steps = o.steps;
    for (double s : {o.reference_step, o.check_step})
        if (s > 0) steps.push_back(s);
    std::sort(steps.begin(), steps.end(), std::greater<double>());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    Section sec;
    sec.title = "Analytic case: Beer-Lambert through a homogeneous volume";
    sec.paragraphs.push_back(
        "A constant volume (value 128, opacity a = 0.05 per reference voxel, no early termination), seen "
        "orthographically through its centre: along x through 40 voxels; obliquely, direction (1, 0.3, 0.2), "
        "through a 16-voxel slab (path 16 |d| / |d_x|); along x through 20 voxels of spacing 2 (40 reference "
        "voxels). Exact opacity 1 - (1 - a)^L. `bound` is the first-order bound step * -ln(1 - a) * (1 - A) "
        "on sampling a path to within one step; `identical` says half-skewed gave the same value as none.");
    Table t{"analytic", {"case", "path L", "exact A", "step", "rendered A", "abs error", "bound", "within bound", "identical"}};
    for (const SlabCase &c : cases) {
        const hso_tools::VolumeFile v = constant_volume(c);
        hso_tools::EngineSession engine(v, o.workers, 0, false, o.simd);
        hso_tools::TransferTable tf;
        tf.rgba = {1.0f, 1.0f, 1.0f, float(a)};
        tf.lo = 0;
        tf.hi = 1;
        const hso_transfer_function_desc tfd = tf.desc();
        hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
        double dir[3];
        const double len = std::sqrt(c.dir[0] * c.dir[0] + c.dir[1] * c.dir[1] + c.dir[2] * c.dir[2]);
        for (int i = 0; i < 3; ++i) dir[i] = c.dir[i] / len;
        const double exact = 1.0 - std::pow(1.0 - a, c.path);
        for (double step : steps) {
            const float none = centre_alpha(engine.get(), c, dir, float(step), Method::None);
            const float hs = centre_alpha(engine.get(), c, dir, float(step), Method::HalfSkewedExact);
            const double error = std::fabs(double(none) - exact);
            const double bound = step * -std::log(1.0 - a) * (1.0 - exact);
            ++findings.images_compared;
            findings.images_identical += none == hs;
            t.add({text_cell(c.what), number_cell(c.path, 3), number_cell(exact, 6), number_cell(step, 5),
                   number_cell(none, 6), number_cell(error, 6), number_cell(bound, 6), bool_cell(error <= bound * 1.05 + 1e-5),
                   bool_cell(none == hs)});
        }
    }
    sec.tables.push_back(t);
    report.sections.push_back(sec);
}

}  // namespace hso_bench
