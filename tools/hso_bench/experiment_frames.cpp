// Frames: what a user asks first. How long does hso take for a 512x512 frame of my kind of data,
// with its defaults, and against what: per dataset and transfer function, hso's default render
// (the octree with exact leaps at step 0.5, as hso-render draws it) beside VTK's fixed-point ray
// caster at its own default (a sample every voxel), when VTK is installed. The report opens with
// this table; the peers section has the error-matched comparison.
#include <cstdio>
#include <limits>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "methods.h"
#include "peer_scene.h"
#include "scene.h"
#include "stats.h"
#include "vtk_driver.h"

namespace hso_bench {
namespace {

constexpr uint32_t kFrameSize = 512;  // the size a user renders, whatever --size the sections use
constexpr double kVtkStep = 1.0;      // vtkFixedPointVolumeRayCastMapper's default sample distance

}  // namespace

void run_frames(const BenchOptions &o, DatasetCache &data, Report &report) {
    Section sec;
    sec.title = "Frame times";
    const std::string vtk_missing = vtk_unavailable_reason();
    Table t{"frames", {"dataset", "tf", "hso ms", "VTK fixed-point ms", "VTK / hso"}};
    std::string vtk_version;
    std::vector<double> ratios;
    for (const std::string &name : o.datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession engine(v, o.workers, 0, false, o.simd);
        for (const std::string &kind : o.tfs) {
            std::fprintf(stderr, "frames: %s %s\n", name.c_str(), kind.c_str());
            const std::vector<hso_tools::ControlPoint> points =
                hso_tools::load_transfer_function(transfer_function_path(o.tf_dir, bd, kind));
            const hso_tools::TransferTable tf = hso_tools::bake_transfer_function(points);
            const hso_transfer_function_desc tfd = tf.desc();
            hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
            const bool shade = shade_for(kind);
            const hso_render_desc scene = scene_desc(v, false, shade, o.step);
            const double hso_ms =
                measure({Variant{engine.get(), Method::OctreeExact}}, scene, kFrameSize, o.warmup, o.frames)[0].median_ms;
            double vtk_ms = std::numeric_limits<double>::quiet_NaN();
            if (vtk_missing.empty()) {
                PeerScene s;
                s.mapper = "fixed-point";
                s.steps = {kVtkStep};
                s.warmup = o.warmup;
                s.frames = o.frames;
                s.threads = o.workers;
                s.size = kFrameSize;
                s.shade = shade;
                const VtkRun r = run_vtk_peer(peer_scene_json(v, points, scene.camera, s), kFrameSize, o.peer_timeout);
                vtk_version = r.vtk_version;
                vtk_ms = median_of(r.steps[0].frame_ms);
                ratios.push_back(vtk_ms / hso_ms);
            }
            t.add({text_cell(name), text_cell(kind), number_cell(hso_ms, 1), number_cell(vtk_ms, 1),
                   ratio_cell(vtk_ms / hso_ms)});
        }
    }
    if (!ratios.empty())
        t.add({text_cell("all"), text_cell("geometric mean"), text_cell("-"), text_cell("-"), ratio_cell(geomean_of(ratios))});
    sec.paragraphs.push_back(
        "Each renderer with its own defaults on " + std::to_string(kFrameSize) + "x" + std::to_string(kFrameSize) +
        " pixels, " + std::to_string(o.workers) + " threads, the benchmark's camera (azimuth 30, elevation 20) and "
        "transfer functions (tools/hso_bench/transfer_functions; the opaque ones shaded): hso's render call with "
        "its default accelerator (octree, exact leaps) at step " + general_cell(o.step).text +
        " (hso-render's), median of " + std::to_string(o.frames) + " frames after " + std::to_string(o.warmup) +
        " warm-up; VTK " + (vtk_version.empty() ? std::string() : vtk_version + " ") +
        "vtkFixedPointVolumeRayCastMapper at its default sample distance (1 voxel), the whole Render() call, as "
        "many frames. The two defaults are not equally accurate: the peers section times hso at the step that "
        "matches VTK's error.");
    if (!vtk_missing.empty())
        sec.paragraphs.push_back("VTK: not run (" + vtk_missing + ").");
    sec.tables.push_back(t);
    report.sections.push_back(sec);
}

}  // namespace hso_bench
