// Peers: VolPack (Lacroute's shear-warp, 1994; one thread) side by side with hso on each
// dataset's scenes, orthographic and unshaded: VolPack renders parallel views only, and its
// lighting is its own. VolPack pre-classifies the volume once per transfer function and then
// renders it with one bilinear sample per slice, so its error against hso's converged image is
// fixed. The headline: the step at which hso's error against that same image comes down to
// VolPack's, and hso's time there with one worker and two, against VolPack's render time.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/core/engine_session.h"
#include "cpu_pinning.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "peer_images.h"
#include "plot.h"
#include "scene.h"
#include "stats.h"
#include "step_search.h"
#include "volpack_driver.h"

namespace hso_bench {
namespace {

std::string step_text(double s) { return general_cell(s).text; }

// hso's image error against `reference` at `step` (one frame; images are the same for every
// worker count, so the two-worker engine renders them).
double hso_rmse(hso_engine *engine, const hso_tools::VolumeFile &v, double step, uint32_t size,
                const std::vector<float> &reference) {
    const std::vector<Variant> variant{Variant{engine, Method::OctreeExact}};
    return image_error(measure(variant, scene_desc(v, true, false, step), size, 0, 1)[0].image, reference).rmse;
}

}  // namespace

void run_volpack(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    Section sec;
    sec.title = "Peers: VolPack";
    const std::string driver = volpack_driver_beside_me();
    const std::string unavailable = volpack_unavailable_reason(driver);
    if (!unavailable.empty()) {
        // main() refuses a run that asked for this peer; a default run gets this note.
        sec.paragraphs.push_back("Skipped: " + unavailable + ".");
        findings.volpack_note = "skipped (" + unavailable + ")";
        report.sections.push_back(sec);
        return;
    }
    const std::string ref_text = step_text(o.peer_reference_step);
    Table scenes{"volpack_scenes",
                 {"dataset", "tf", "slices along", "opacity exponent", "classified MiB", "octree ms", "classify ms",
                  "hso tf change ms", "render ms", "RMSE vs hso", "max abs vs hso", "RMSE vs hso (bytes read as midpoints)",
                  "8-bit floor RMSE"}};
    Table ladder{"volpack_hso_steps", {"dataset", "tf", "step", "hso RMSE vs own", "hso ms (2 workers)"}};
    Table headline{"volpack_headline",
                   {"dataset", "tf", "VolPack RMSE", "VolPack ms", "hso step", "hso RMSE", "hso ms (1 worker)",
                    "hso ms (2 workers)", "ratio (1 worker)", "ratio (2 workers)", "coarsest measured step as good"}};
    std::string version;
    // VolPack's one thread and hso's one worker on the same CPU, the fastest (cpu_pinning.h).
    const std::vector<CpuSpeed> speeds = calibrate_cpus();
    const int cpu = fastest_cpu(speeds);
    const auto volpack_render = [&](const std::string &scene_text) {
        const PinnedThread pin(cpu);   // the driver's process inherits the pin
        return run_volpack_peer(driver, scene_text, o.size, o.peer_timeout);
    };
    for (const std::string &name : o.peer_datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession one(v, 1, 0, false, o.simd), two(v, 2, 0, false, o.simd);
        for (const std::string &kind : o.tfs) {
            std::fprintf(stderr, "peers: VolPack %s %s\n", name.c_str(), kind.c_str());
            const std::string tf_label = kind + (shade_for(kind) ? " (unshaded)" : "");
            const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, kind));
            const hso_transfer_function_desc tfd = tf.desc();
            hso_tools::check(hso_engine_set_transfer_function(one.get(), &tfd), "transfer function");
            // hso's price of a transfer-function change, as the engine times it (two workers).
            std::vector<double> hso_tf_ms;
            for (uint32_t r = 0; r < o.tf_repeats; ++r) {
                hso_tools::check(hso_engine_set_transfer_function(two.get(), &tfd), "transfer function");
                hso_tf_ms.push_back(double(two.info().transfer_function_ns) * 1e-6);
            }
            const std::vector<Variant> hso_one{Variant{one.get(), Method::OctreeExact, cpu}};
            const std::vector<Variant> hso_two{Variant{two.get(), Method::OctreeExact}};
            auto scene = [&](double step) { return scene_desc(v, true, false, step); };

            const std::vector<float> reference = measure(hso_two, scene(o.peer_reference_step), o.size, 0, 1)[0].image;
            VolpackSettings vs;
            vs.size = o.size;
            vs.warmup = o.warmup;
            vs.frames = o.frames;
            vs.classifications = o.tf_repeats;
            const std::string scene_text = volpack_scene_text(v, tf, scene(1.0).camera, vs);
            VolpackRun vp = volpack_render(scene_text);
            version = vp.version;
            const ImageError e = image_error(vp.image, reference);
            const ImageError midpoint = image_error(vp.midpoint, reference);
            const ImageError floor = image_error(quantised(reference), reference);
            if (!o.out_dir.empty()) {
                const std::string file = "volpack_" + name + "_" + kind + ".png";
                write_side_by_side(o.out_dir + "/" + file, reference, vp.image, o.size);
                sec.plots.push_back(Plot{file, name + " " + tf_label + ", orthographic: hso at step " + ref_text +
                                                   " | VolPack | difference x 10 (RMSE " + number_cell(e.rmse, 4).text +
                                                   ")"});
            }

            // hso's steps against its converged image, then the step that reaches VolPack's error.
            std::vector<double> rmse;
            Series hso_series;
            hso_series.name = "hso, 2 workers";
            for (double step : o.volpack_steps) {
                const Measurement m = measure(hso_two, scene(step), o.size, o.warmup, o.error_frames)[0];
                rmse.push_back(image_error(m.image, reference).rmse);
                ladder.add({text_cell(name), text_cell(tf_label), text_cell(step_text(step)), number_cell(rmse.back(), 6),
                            number_cell(m.median_ms, 1)});
                hso_series.x.push_back(rmse.back());
                hso_series.y.push_back(m.median_ms);
                hso_series.labels.push_back("step " + step_text(step));
            }
            double coarsest = 0;
            for (size_t i = 0; i < rmse.size(); ++i)
                if (rmse[i] <= e.rmse) coarsest = std::max(coarsest, o.volpack_steps[i]);
            const double step = coarsest_step_reaching(o.volpack_steps, rmse, e.rmse, [&](double at) {
                return hso_rmse(two.get(), v, at, o.size, reference);
            });

            // Rounds alternate VolPack's process and hso's two engines, so load from elsewhere hits
            // all three; the first VolPack run above is round 0.
            std::vector<double> vp_ms = vp.render_ms, classify_ms = vp.classify_ms, one_ms, two_ms;
            double hso_err = NAN;
            for (uint32_t round = 0; step > 0 && round < o.peer_rounds; ++round) {
                if (round > 0) {
                    const VolpackRun again = volpack_render(scene_text);
                    vp_ms.insert(vp_ms.end(), again.render_ms.begin(), again.render_ms.end());
                    classify_ms.insert(classify_ms.end(), again.classify_ms.begin(), again.classify_ms.end());
                }
                const Measurement m1 = measure(hso_one, scene(step), o.size, o.warmup, o.frames)[0];
                const Measurement m2 = measure(hso_two, scene(step), o.size, o.warmup, o.frames)[0];
                one_ms.insert(one_ms.end(), m1.ms.begin(), m1.ms.end());
                two_ms.insert(two_ms.end(), m2.ms.begin(), m2.ms.end());
                hso_err = image_error(m2.image, reference).rmse;
            }
            const double vp_median = median_of(vp_ms);
            scenes.add({text_cell(name), text_cell(tf_label), text_cell(vp.principal_axis),
                        number_cell(vp.opacity_exponent, 4), number_cell(double(vp.classified_bytes) / 1048576.0, 1),
                        number_cell(vp.octree_ms, 1), number_cell(median_of(classify_ms), 1),
                        number_cell(median_of(hso_tf_ms), 3), number_cell(vp_median, 2),
                        number_cell(e.rmse, 6), number_cell(e.max_abs, 4), number_cell(midpoint.rmse, 6),
                        number_cell(floor.rmse, 6)});
            if (step > 0) {
                const double ms1 = median_of(one_ms), ms2 = median_of(two_ms);
                headline.add({text_cell(name), text_cell(tf_label), number_cell(e.rmse, 6), number_cell(vp_median, 2),
                              number_cell(step, 3), number_cell(hso_err, 6), number_cell(ms1, 1), number_cell(ms2, 1),
                              ratio_cell(vp_median / ms1), ratio_cell(vp_median / ms2),
                              text_cell(step_text(coarsest))});
                findings.volpack_over_hso_one.push_back(vp_median / ms1);
                findings.volpack_over_hso_two.push_back(vp_median / ms2);
            } else {
                headline.add({text_cell(name), text_cell(tf_label), number_cell(e.rmse, 6), number_cell(vp_median, 2),
                              text_cell("none of the steps"), text_cell("-"), text_cell("-"), text_cell("-"),
                              text_cell("-"), text_cell("-"), text_cell("-")});
            }
            if (!o.out_dir.empty()) {
                Series vp_point;
                vp_point.name = "VolPack, 1 thread";
                vp_point.x = {e.rmse};
                vp_point.y = {vp_median};
                vp_point.labels = {"VolPack"};
                const std::string file = "volpack_speed_error_" + name + "_" + kind + ".png";
                PlotSpec spec;
                spec.title = name + " (" + tf_label + ", orthographic): hso and VolPack, time against error";
                spec.x_label = "RMSE against hso's step " + ref_text + " image";
                spec.y_label = "median ms";
                const std::string problem = write_plot(o.out_dir + "/" + file, spec, {hso_series, vp_point});
                if (!problem.empty()) std::fprintf(stderr, "hso-bench: plot %s\n", problem.c_str());
                sec.plots.push_back(Plot{file, name + " " + tf_label + ": hso and VolPack, time against RMSE"});
            }
        }
    }
    sec.paragraphs.push_back(
        "VolPack " + version + " (Debian libvolpack1-dev; driver hso-volpack-peer, tools/hso_bench/volpack_peer.cpp, "
        "a process of its own) renders each dataset's scene with hso's volume, hso's transfer-function table "
        "looked up at each voxel value (colour in its lookup shader, no lighting; opacity in its classifier), "
        "hso's orthographic camera (the orbit of the other sections, parallel, as high as the volume's "
        "diagonal), " + std::to_string(o.size) + "x" + std::to_string(o.size) + " pixels, early termination at "
        "hso's 0.99, and its min-max octree; one thread (VolPack has no other). hso renders the same scenes "
        "unshaded with its default accelerator (octree, exact leaps); the opaque transfer functions are shown "
        "unshaded too.");
    sec.paragraphs.push_back(
        "VolPack's conventions, which the driver's matrix takes care of (and the volpack_peer test checks on a "
        "small volume): it has no voxel spacing, so its model matrix stretches the voxel indices by hso's "
        "spacing; it composites towards decreasing image depth, the opposite of what its manual's \"the viewer "
        "looks down -z\" implies; its pixel x samples image coordinate x where hso's ray of pixel x passes "
        "through x + 0.5, so the map carries the half-pixel offset. It corrects opacity for a ray's path "
        "through one slice in voxel-index units, hso per smallest spacing of world distance: for anisotropic "
        "data (cthead) the driver raises hso's opacities to the *opacity exponent* that makes the two agree "
        "for this view, which ties the classification to the view. VolPack keeps each voxel's opacity in 8 "
        "bits by truncation, which loses every voxel under 1/255 (hydrogen's RMSE went from 0.0015 to 0.0069): "
        "the driver adds half a quantum to each non-zero opacity so that it rounds. Its image is 8-bit, also "
        "truncated, and is scored as VolPack wrote it (byte / 255); *bytes read as midpoints* scores (b + 0.5) "
        "/ 255 for b > 0 instead, the unbiased reading, which comes out higher on most scenes because "
        "VolPack's pre-classified images are a little more opaque than hso's and truncation offsets part of "
        "that. The *8-bit floor* is hso's reference rounded to 8 bits against itself.");
    sec.paragraphs.push_back(
        "Times: VolPack's *classify* is vpClassifyVolume with the octree (its three run-length encoded copies, "
        "paid on every transfer-function change), *hso tf change* hso_engine_set_transfer_function as the engine "
        "times it (hso_engine_info.transfer_function_ns, two workers), *octree* VolPack's min-max octree (once "
        "per volume), *render* vpRenderClassifiedVolume into the "
        "caller's buffer; hso's is its render call. Medians over " + std::to_string(o.peer_rounds) +
        " round(s) x " + std::to_string(o.frames) + " frames after " + std::to_string(o.warmup) +
        " warm-up (" + std::to_string(o.tf_repeats) + " classifications per round), rounds alternating the "
        "VolPack process and hso's one- and two-worker engines. " + pinning_text(speeds, cpu,
        "VolPack's process and hso's one-worker engine") + " hso's two-worker engine runs on every CPU.");
    sec.paragraphs.push_back(
        "Headline: VolPack's RMSE against hso's step " + ref_text + " image (premultiplied RGBA, all four "
        "channels), and the coarsest hso step whose RMSE against that image is at most VolPack's: bracketed "
        "by the measured steps (the last column names the coarsest measured one), then halved six times in "
        "log(step), each midpoint rendered and scored; *hso RMSE* is that step's (where the coarsest measured "
        "step already meets it, that step: a coarser one might too). hso's error does not fall monotonically "
        "with the step at this scale (its fixed lattice rings), so this is a step where it crosses VolPack's, "
        "not always the coarsest. The ratios are VolPack's render time / hso's at that step: above 1x, hso is "
        "faster.");
    sec.tables.push_back(scenes);
    sec.tables.push_back(ladder);
    sec.tables.push_back(headline);
    report.sections.push_back(sec);
}

}  // namespace hso_bench
