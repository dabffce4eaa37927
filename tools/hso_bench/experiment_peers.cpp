// Peers: VTK 9 side by side with hso on each dataset's translucent and opaque scene. First the
// two renderers' converged images (a fine step) are compared, to show the scenes match; then
// each renders the steps, hso and VTK rounds alternating so load from elsewhere hits both,
// and each step's image is scored against the renderer's own converged image and against
// hso's. The headline: the time hso needs to reach the error VTK's fixed-point mapper has at
// its default sample distance (1 voxel), against VTK's time there. run_peers runs this and
// the VolPack peer (experiment_volpack.cpp), each as --peers asks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "peer_images.h"
#include "peer_scene.h"
#include "plot.h"
#include "scene.h"
#include "stats.h"
#include "step_search.h"
#include "vtk_driver.h"

namespace hso_bench {
namespace {

// One renderer's measurements of one scene, per step (o.steps order); times over all rounds.
struct Curve {
    std::string name;
    std::vector<std::vector<double>> ms, frame_ms;   // hso: ms = frame_ms = the render call
    std::vector<std::vector<float>> images;          // the last round's
    std::vector<float> reference;                    // at the reference step
};

std::string step_text(double s) { return general_cell(s).text; }

// The headline's hso candidates beside the curve's plain steps: what the knobs section finds can
// be fastest at an error (a coarser plain step, and pre-integration at coarse steps).
struct Config {
    double step;
    bool preintegrate;
};
// Plain step 8 brackets a crossing past step 4 (hydrogen's translucent scene is as good as VTK
// at step 4 by a factor of two).
constexpr Config kExtraConfigs[] = {{4, false}, {8, false}, {4, true}, {2, true}, {1, true}, {0.5, true}};

std::string config_text(const Config &c) {
    return (c.preintegrate ? "pre-integrated, step " : "step ") + step_text(c.step);
}

void run_vtk(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    Section sec;
    sec.title = "Peers: VTK";
    const std::string unavailable = vtk_unavailable_reason();
    if (!unavailable.empty()) {
        // main() refuses a run that asked for the peer; a default run gets this note.
        sec.paragraphs.push_back("Skipped: " + unavailable + ".");
        findings.peers_note = "skipped (" + unavailable + ")";
        report.sections.push_back(sec);
        return;
    }
    std::vector<std::string> mappers = o.peer_mappers;
    const size_t n_steps = o.steps.size();
    const auto one = std::find(o.steps.begin(), o.steps.end(), 1.0);
    const long step_one = one == o.steps.end() ? -1 : long(one - o.steps.begin());
    std::string vtk_version;

    Table match{"peers_scene_match", {"dataset", "tf", "step", "renderer", "RMSE vs hso", "max abs vs hso",
                                      "8-bit floor RMSE", "renderer ms"}};
    Table steps{"peers_speed_error", {"dataset", "tf", "step", "renderer", "median ms", "median frame ms",
                                      "RMSE vs own", "max abs vs own", "RMSE vs hso", "frames"}};
    Table headline{"peers_headline", {"dataset", "tf", "VTK step-1 RMSE", "VTK ray cast ms", "VTK frame ms",
                                      "hso configuration", "hso RMSE", "hso ms", "ray cast ratio", "frame ratio"}};
    for (const std::string &name : o.peer_datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession engine(v, o.workers, 0, false, o.simd);
        // Pre-integration: one engine per step, as the knobs section has (a render at another step
        // than an engine's last rebakes its segment table).
        std::map<double, std::unique_ptr<hso_tools::EngineSession>> pre_engines;
        for (const Config &c : kExtraConfigs)
            if (c.preintegrate && !pre_engines.count(c.step))
                pre_engines[c.step] = std::make_unique<hso_tools::EngineSession>(v, o.workers, 0, false, o.simd, true);
        for (const std::string &kind : o.tfs) {
            std::fprintf(stderr, "peers: %s %s\n", name.c_str(), kind.c_str());
            const std::vector<hso_tools::ControlPoint> points =
                hso_tools::load_transfer_function(transfer_function_path(o.tf_dir, bd, kind));
            const hso_tools::TransferTable tf = hso_tools::bake_transfer_function(points);
            const hso_transfer_function_desc tfd = tf.desc();
            hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
            for (auto &e : pre_engines)
                hso_tools::check(hso_engine_set_transfer_function(e.second->get(), &tfd), "transfer function");
            const bool shade = shade_for(kind);
            // hso's default accelerator (the conventional octree, exact leaps): what hso-render uses.
            const std::vector<Variant> hso_variant{Variant{engine.get(), Method::OctreeExact}};
            const hso_camera camera = scene_desc(v, false, shade, 1.0).camera;
            auto vtk_json = [&](const std::string &mapper, const std::vector<double> &at, unsigned warmup,
                                unsigned frames) {
                PeerScene s;
                s.mapper = mapper;
                s.steps = at;
                s.warmup = warmup;
                s.frames = frames;
                s.threads = o.workers;
                s.size = o.size;
                s.shade = shade;
                return peer_scene_json(v, points, camera, s);
            };

            // The converged images, and how far apart they are.
            std::vector<Curve> curves(1 + mappers.size());
            curves[0].name = "hso";
            const Measurement href =
                measure(hso_variant, scene_desc(v, false, shade, o.peer_reference_step), o.size, 0, 1)[0];
            curves[0].reference = href.image;
            const ImageError floor = image_error(quantised(href.image), href.image);
            match.add({text_cell(name), text_cell(kind), text_cell(step_text(o.peer_reference_step)), text_cell("hso"),
                       number_cell(0, 6), number_cell(0, 5), number_cell(floor.rmse, 6), number_cell(href.median_ms, 1)});
            for (size_t m = 0; m < mappers.size(); ++m) {
                Curve &c = curves[1 + m];
                c.name = "VTK " + mappers[m];
                const VtkRun r = run_vtk_peer(vtk_json(mappers[m], {o.peer_reference_step}, 0, 1), o.size, o.peer_timeout);
                vtk_version = r.vtk_version;
                c.reference = r.steps[0].image;
                const ImageError e = image_error(c.reference, href.image);
                match.add({text_cell(name), text_cell(kind), text_cell(step_text(o.peer_reference_step)),
                           text_cell(c.name), number_cell(e.rmse, 6), number_cell(e.max_abs, 5),
                           number_cell(floor.rmse, 6), number_cell(median_of(r.steps[0].frame_ms), 1)});
                if (!o.out_dir.empty()) {
                    const std::string file = "peers_" + name + "_" + kind + "_" + mappers[m] + ".png";
                    write_side_by_side(o.out_dir + "/" + file, href.image, c.reference, o.size);
                    sec.plots.push_back(Plot{file, name + " " + kind + ", step " + step_text(o.peer_reference_step) +
                                                       ": hso | " + c.name + " | difference x 10 (RMSE " +
                                                       number_cell(e.rmse, 4).text + ")"});
                }
            }

            // The steps, rounds alternating: hso's steps and extra configurations, then each VTK
            // mapper's (one process).
            const size_t n_extra = std::size(kExtraConfigs);
            std::vector<std::vector<double>> extra_ms(n_extra);
            std::vector<std::vector<float>> extra_images(n_extra);
            for (Curve &c : curves) {
                c.ms.assign(n_steps, {});
                c.frame_ms.assign(n_steps, {});
                c.images.assign(n_steps, {});
            }
            for (uint32_t round = 0; round < o.peer_rounds; ++round) {
                for (size_t i = 0; i < n_steps; ++i) {
                    const Measurement mh =
                        measure(hso_variant, scene_desc(v, false, shade, o.steps[i]), o.size, o.warmup, o.error_frames)[0];
                    curves[0].ms[i].insert(curves[0].ms[i].end(), mh.ms.begin(), mh.ms.end());
                    curves[0].frame_ms[i].insert(curves[0].frame_ms[i].end(), mh.ms.begin(), mh.ms.end());
                    curves[0].images[i] = mh.image;
                }
                for (size_t i = 0; i < n_extra; ++i) {
                    const Config &c = kExtraConfigs[i];
                    hso_render_desc rd = scene_desc(v, false, shade, c.step);
                    rd.preintegrate = c.preintegrate ? 1 : 0;
                    const std::vector<Variant> variant{
                        Variant{c.preintegrate ? pre_engines.at(c.step)->get() : engine.get(), Method::OctreeExact}};
                    const Measurement mh = measure(variant, rd, o.size, o.warmup, o.error_frames)[0];
                    extra_ms[i].insert(extra_ms[i].end(), mh.ms.begin(), mh.ms.end());
                    extra_images[i] = mh.image;
                }
                for (size_t m = 0; m < mappers.size(); ++m) {
                    const VtkRun r = run_vtk_peer(vtk_json(mappers[m], o.steps, o.warmup, o.error_frames), o.size,
                                                  o.peer_timeout);
                    Curve &c = curves[1 + m];
                    for (size_t i = 0; i < n_steps && i < r.steps.size(); ++i) {
                        const VtkStepResult &s = r.steps[i];
                        // The GPU mapper's events bracket only the submission of its work; its
                        // frame (Render() returns after the image is read back) is its time.
                        const std::vector<double> &main = mappers[m] == "gpu" ? s.frame_ms : s.raycast_ms;
                        c.ms[i].insert(c.ms[i].end(), main.begin(), main.end());
                        c.frame_ms[i].insert(c.frame_ms[i].end(), s.frame_ms.begin(), s.frame_ms.end());
                        c.images[i] = s.image;
                    }
                }
            }

            std::vector<Series> series;
            std::vector<double> own_rmse0;   // hso's, per step
            for (size_t k = 0; k < curves.size(); ++k) {
                const Curve &c = curves[k];
                Series sr;
                sr.name = k == 0 ? "hso (render)" : c.name + (mappers[k - 1] == "gpu" ? " (frame)" : " (ray cast)");
                for (size_t i = 0; i < n_steps; ++i) {
                    if (c.images[i].empty()) continue;
                    const ImageError own = image_error(c.images[i], c.reference);
                    const ImageError vs_hso = image_error(c.images[i], curves[0].reference);
                    if (k == 0) own_rmse0.push_back(own.rmse);
                    steps.add({text_cell(name), text_cell(kind), text_cell(step_text(o.steps[i])), text_cell(c.name),
                               number_cell(median_of(c.ms[i]), 1), number_cell(median_of(c.frame_ms[i]), 1),
                               number_cell(own.rmse, 6), number_cell(own.max_abs, 5), number_cell(vs_hso.rmse, 6),
                               count_cell(c.ms[i].size())});
                    sr.x.push_back(own.rmse);
                    sr.y.push_back(median_of(c.ms[i]));
                    sr.labels.push_back("step " + step_text(o.steps[i]));
                }
                series.push_back(sr);
            }
            for (size_t i = 0; i < n_extra; ++i) {
                const ImageError e = image_error(extra_images[i], curves[0].reference);
                steps.add({text_cell(name), text_cell(kind), text_cell(config_text(kExtraConfigs[i])), text_cell("hso"),
                           number_cell(median_of(extra_ms[i]), 1), number_cell(median_of(extra_ms[i]), 1),
                           number_cell(e.rmse, 6), number_cell(e.max_abs, 5), number_cell(e.rmse, 6),
                           count_cell(extra_ms[i].size())});
            }
            if (!o.out_dir.empty()) {
                const std::string file = "peers_speed_error_" + name + "_" + kind + ".png";
                PlotSpec spec;
                spec.title = name + " (" + kind + "): hso and VTK, time against error";
                spec.x_label = "RMSE against the renderer's own step " + step_text(o.peer_reference_step) + " image";
                spec.y_label = "median ms";
                const std::string problem = write_plot(o.out_dir + "/" + file, spec, series);
                if (!problem.empty()) std::fprintf(stderr, "hso-bench: plot %s\n", problem.c_str());
                sec.plots.push_back(Plot{file, name + " " + kind + ": hso and VTK, time against RMSE"});
            }

            // The headline: VTK fixed-point at step 1 against hso's fastest configuration as good.
            const auto fixed = std::find(mappers.begin(), mappers.end(), "fixed-point");
            if (step_one >= 0 && fixed != mappers.end() && own_rmse0.size() == n_steps) {
                const Curve &c = curves[1 + size_t(fixed - mappers.begin())];
                const double vtk_err = image_error(c.images[size_t(step_one)], c.reference).rmse;
                const double vtk_cast = median_of(c.ms[size_t(step_one)]), vtk_frame = median_of(c.frame_ms[size_t(step_one)]);
                struct Candidate {
                    std::string what;
                    double rmse, ms;
                };
                std::vector<Candidate> candidates;
                for (size_t i = 0; i < n_steps; ++i)
                    candidates.push_back({config_text({o.steps[i], false}), own_rmse0[i], median_of(curves[0].ms[i])});
                for (size_t i = 0; i < n_extra; ++i)
                    candidates.push_back({config_text(kExtraConfigs[i]),
                                          image_error(extra_images[i], curves[0].reference).rmse, median_of(extra_ms[i])});
                // The coarsest plain step as good as VTK, between the measured ones (as the VolPack
                // headline finds its step), measured as many frames as each step above.
                std::vector<double> plain_steps(o.steps.begin(), o.steps.end()), plain_rmse = own_rmse0;
                for (size_t i = 0; i < n_extra; ++i)
                    if (!kExtraConfigs[i].preintegrate) {
                        plain_steps.push_back(kExtraConfigs[i].step);
                        plain_rmse.push_back(candidates[n_steps + i].rmse);
                    }
                const double found = coarsest_step_reaching(plain_steps, plain_rmse, vtk_err, [&](double at) {
                    const hso_render_desc d = scene_desc(v, false, shade, at);
                    return image_error(measure(hso_variant, d, o.size, 0, 1)[0].image, curves[0].reference).rmse;
                });
                if (found > 0 && std::find(plain_steps.begin(), plain_steps.end(), found) == plain_steps.end()) {
                    std::vector<double> ms;
                    std::vector<float> image;
                    for (uint32_t round = 0; round < o.peer_rounds; ++round) {
                        const Measurement mh =
                            measure(hso_variant, scene_desc(v, false, shade, found), o.size, o.warmup, o.error_frames)[0];
                        ms.insert(ms.end(), mh.ms.begin(), mh.ms.end());
                        image = mh.image;
                    }
                    const ImageError e = image_error(image, curves[0].reference);
                    const std::string what = "step " + number_cell(found, 3).text + " (bisected)";
                    steps.add({text_cell(name), text_cell(kind), text_cell(what), text_cell("hso"),
                               number_cell(median_of(ms), 1), number_cell(median_of(ms), 1), number_cell(e.rmse, 6),
                               number_cell(e.max_abs, 5), number_cell(e.rmse, 6), count_cell(ms.size())});
                    candidates.push_back({what, e.rmse, median_of(ms)});
                }
                const Candidate *best = nullptr;
                for (const Candidate &k : candidates)
                    if (k.rmse <= vtk_err && (!best || k.ms < best->ms)) best = &k;
                if (best) {
                    const double hso_ms = best->ms;
                    headline.add({text_cell(name), text_cell(kind), number_cell(vtk_err, 6), number_cell(vtk_cast, 1),
                                  number_cell(vtk_frame, 1), text_cell(best->what), number_cell(best->rmse, 6),
                                  number_cell(hso_ms, 1), ratio_cell(vtk_cast / hso_ms), ratio_cell(vtk_frame / hso_ms)});
                    findings.vtk_over_hso_raycast.push_back(vtk_cast / hso_ms);
                    findings.vtk_over_hso_frame.push_back(vtk_frame / hso_ms);
                } else {
                    headline.add({text_cell(name), text_cell(kind), number_cell(vtk_err, 6), number_cell(vtk_cast, 1),
                                  number_cell(vtk_frame, 1), text_cell("none of the configurations"), text_cell("-"),
                                  text_cell("-"), text_cell("-"), text_cell("-")});
                }
            }
        }
    }
    sec.paragraphs.push_back(
        "VTK " + vtk_version + " (Debian python3-vtk9, /usr/bin/python3, offscreen under xvfb-run; driver "
        "tools/hso_bench/vtk_peer.py) renders each scene with hso's volume and spacing, control points "
        "(ScalarOpacityUnitDistance = the smallest spacing, so its opacity correction is hso's), camera "
        "(position, focal point, view up, vertical view angle; perspective), " + std::to_string(o.size) + "x" +
        std::to_string(o.size) + " pixels, sample distance = step x the smallest spacing (AutoAdjustSampleDistances "
        "off), " + std::to_string(o.workers) + " threads, and for the opaque scenes hso's Blinn-Phong headlight "
        "(ambient 0.25, diffuse 0.75, specular 0.3, power 32). Mappers: vtkFixedPointVolumeRayCastMapper (the "
        "peer) and vtkGPUVolumeRayCastMapper on Mesa llvmpipe (reference only). hso uses its default "
        "accelerator (octree, exact leaps).");
    sec.paragraphs.push_back(
        "Times: hso's is its render call (hso_render_stats). VTK's *ray cast* time is the fixed-point mapper's "
        "VolumeMapperRenderStartEvent to VolumeMapperRenderEndEvent (ray casting plus drawing its image into "
        "the window); its *frame* time is the whole vtkRenderWindow::Render() call; for the GPU mapper the "
        "frame time is the one shown. Medians over " + std::to_string(o.peer_rounds) + " round(s) x " +
        std::to_string(o.error_frames) + " frames after " + std::to_string(o.warmup) + " warm-up per step; "
        "rounds alternate hso and VTK processes. So the *ray cast ratio* is VTK's mapper time / hso's render, "
        "the *frame ratio* VTK's whole frame / hso's render.");
    sec.paragraphs.push_back(
        "Images: premultiplied RGBA compared over all four channels (as the error section). VTK's window is "
        "8-bit: the driver renders the last frame over black (colour) and over white (alpha = 1 - (white - "
        "black)), so VTK's images carry 8-bit rounding; the *8-bit floor* column is hso's reference rounded to "
        "8 bits against itself. VTK places its volume box at the outer voxel centres, hso half a voxel "
        "further out, so the rim of the volume differs by up to half a voxel. Errors *vs own* are against the "
        "renderer's own step " + step_text(o.peer_reference_step) + " image, *vs hso* against hso's.");
    sec.paragraphs.push_back(
        "Headline: per scene, VTK fixed-point's RMSE at step 1 (its default sample distance) against its own "
        "converged image; hso's fastest measured configuration whose RMSE against hso's converged image is at "
        "most that, among the plain steps above, plain steps 4 and 8 and pre-integration at steps 4, 2, 1 and 0.5 "
        "(each measured in the same rounds), and the coarsest plain step between the measured ones that is "
        "as good (bisected in log(step) as the VolPack headline finds its step, then timed in as many rounds "
        "and frames, after the rounds; 'bisected' in the tables); named per row; the ratios of VTK's time at "
        "step 1 to hso's there.");
    sec.tables.push_back(match);
    sec.tables.push_back(steps);
    sec.tables.push_back(headline);
    report.sections.push_back(sec);
}

}  // namespace

void run_peers(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    if (has(o.peers, "vtk")) run_vtk(o, data, report, findings);
    if (has(o.peers, "volpack")) run_volpack(o, data, report, findings);
}

}  // namespace hso_bench
