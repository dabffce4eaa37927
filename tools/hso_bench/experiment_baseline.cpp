// Side by side with an older engine: every scene of the paper section rendered by an older
// build's hso-render (--baseline-render) and by this build's, as separate processes with the same
// explicit arguments, alternating, so both meet the same machine load. Both run the default
// accelerator; each reports the median of its hso_render calls alone (no loading, no octree
// build). Their float images must be identical, and this build's must equal the bench's own
// render of the scene (which shows the command line describes the paper section's scene).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <set>

#include "child_process.h"
#include "common/core/engine_session.h"
#include "common/core/tool_error.h"
#include "experiments.h"
#include "image_metrics.h"
#include "image_read.h"
#include "render_process.h"
#include "scene.h"
#include "stats.h"

namespace hso_bench {
namespace {

std::string join_words(const std::vector<std::string> &words) {
    std::string s;
    for (const std::string &w : words) s += (s.empty() ? "" : " ") + w;
    return s;
}

// A directory for the processes' images, removed with everything in it at the end.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() / ("hso-bench-baseline-" + std::to_string(getpid()));
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

// Shortest text that reads back as the same double.
std::string exact_text(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// hso-render's arguments for the scene scene_desc() builds (scene.h): the same transfer-function
// file, orbit camera, size, step and workers; no jitter and a transparent background, as
// scene_desc leaves them; Blinn-Phong for the opaque transfer function; the default accelerator
// spelt out (octree, exact leaps, the engine's default resume).
std::vector<std::string> scene_args(const BenchOptions &o, const BenchDataset &d, const std::string &kind,
                                    bool parallel, const std::string &image) {
    std::vector<std::string> a{o.data_dir + "/" + d.file, "--tf", transfer_function_path(o.tf_dir, d, kind),
                               "--azimuth", exact_text(kAzimuth), "--elevation", exact_text(kElevation),
                               "--distance", exact_text(kDistance)};
    if (parallel) a.push_back("--ortho");
    else a.insert(a.end(), {"--fov", exact_text(kFov)});
    const std::string size = std::to_string(o.size);
    a.insert(a.end(), {"--size", size + "x" + size, "--step", exact_text(o.step), "--threads", std::to_string(o.workers),
                       "--frames", std::to_string(o.frames), "--no-jitter", "--background", "0,0,0,0"});
    if (shade_for(kind)) a.push_back("--shade");
    a.insert(a.end(), {"--accel", "octree", "--leap", "exact", "--json", "-o", image});
    return a;
}

void require_executable(const std::string &path, const std::string &what) {
    if (access(path.c_str(), X_OK) != 0) throw hso_tools::ToolError(what + " " + path + ": not an executable file");
}

// The bench's own render of the scene (default accelerator), RGBA32F.
std::vector<float> bench_render(hso_engine *engine, const hso_render_desc &scene, uint32_t size) {
    std::vector<float> pixels(size_t(size) * size * 4, 0.0f);
    hso_image im{};
    im.pixels = pixels.data();
    im.width = im.height = size;
    im.format = HSO_FORMAT_RGBA32F;
    hso_tools::check(hso_render(engine, &scene, &im, nullptr), "render");
    return pixels;
}

struct SceneResult {
    std::string kind, projection;
    double ratio;
    bool identical;
};

// Whether an hso-render knows --index-orbit (builds since the datasets are shown upright by
// default): such a baseline gets it too, so both builds render the same view; an older one has
// only that orbit.
bool knows_index_orbit(const std::string &render) {
    const ProcessResult r = run_process({render, "--help"});
    return (r.out + r.err).find("--index-orbit") != std::string::npos;
}

// ns per unit of work per core: a render's time over both workers, divided by the work.
double ns_per_core(double ms, uint32_t workers, double count) {
    return count > 0 ? ms * 1e6 * workers / count : std::nan("");
}

}  // namespace

void run_baseline(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    const std::string &label = o.baseline_label;
    Section sec;
    sec.title = "Side by side with " + label;
    if (o.baseline_render.empty()) {
        sec.paragraphs.push_back(
            "Skipped: no `--baseline-render PATH` was given. Give it an hso-render built from commit " + label +
            " (an older build with the same options minus `--simd`) to time the default accelerator of both "
            "engines side by side and compare their images.");
        report.sections.push_back(sec);
        return;
    }
    const std::string render = o.render.empty() ? executable_directory() + "/hso-render" : o.render;
    require_executable(o.baseline_render, "--baseline-render");
    require_executable(render, o.render.empty() ? "this build's hso-render (beside hso-bench; or give --render)" : "--render");
    const TempDir dir;
    const std::string old_image = (dir.path / "baseline.exr").string(), new_image = (dir.path / "this.exr").string();
    // The orbit hso-bench's scenes use, which hso-render no longer takes by default for bonsai,
    // teapot and cthead (to the old build too when it knows the option); and, for this build only,
    // a forced level (the old build may have none).
    std::vector<std::string> extra{"--index-orbit"}, old_extra;
    if (knows_index_orbit(o.baseline_render)) old_extra.push_back("--index-orbit");
    if (o.simd != HSO_SIMD_AUTO) extra.insert(extra.end(), {"--simd", hso_tools::simd_name(o.simd)});

    Table scenes{"baseline", {"dataset", "tf", "projection", label + " ms", "this build ms", label + " / this build",
                              "identical", "this build = bench render", "ns / sample / core", "ns / ray hit / core",
                              "samples / run", "node visits / ray hit"}};
    Table scaling{"baseline_steps", {"dataset", "tf", "step", label + " ms", "this build ms", label + " / this build",
                                     label + " ns / ray hit / core", "this build ns / ray hit / core",
                                     label + " node visits / ray hit", "this build node visits / ray hit",
                                     "this build ms / its step-1 ms"}};
    std::vector<SceneResult> results;
    std::set<std::string> levels_seen;
    for (const std::string &name : o.datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession engine(v, o.workers, 0, false, o.simd);
        for (const std::string &kind : o.tfs) {
            const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, kind));
            const hso_transfer_function_desc tfd = tf.desc();
            hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
            for (const std::string &projection : o.projections) {
                std::fprintf(stderr, "baseline: %s %s %s\n", name.c_str(), kind.c_str(), projection.c_str());
                const bool parallel = projection == "parallel";
                std::vector<std::string> old_args = scene_args(o, bd, kind, parallel, old_image);
                old_args.insert(old_args.end(), old_extra.begin(), old_extra.end());
                std::vector<std::string> new_args = scene_args(o, bd, kind, parallel, new_image);
                new_args.insert(new_args.end(), extra.begin(), extra.end());
                std::vector<double> old_ms, new_ms;
                RenderProcess counted{};
                for (uint32_t round = 0; round < o.baseline_rounds; ++round)
                    for (int turn = 0; turn < 2; ++turn) {
                        // Old first in even rounds, new first in odd ones.
                        if ((turn == 0) == (round % 2 == 0)) {
                            old_ms.push_back(run_render_process(o.baseline_render, old_args).render_median_ms);
                        } else {
                            counted = run_render_process(render, new_args);
                            new_ms.push_back(counted.render_median_ms);
                            levels_seen.insert(counted.simd.empty() ? "unknown" : counted.simd);
                        }
                    }
                uint32_t w0, h0, w1, h1;
                const std::vector<float> old_px = read_rgba32f(old_image, &w0, &h0);
                const std::vector<float> new_px = read_rgba32f(new_image, &w1, &h1);
                const bool identical = w0 == w1 && h0 == h1 && differing_floats(old_px, new_px) == 0;
                ++findings.baseline_compared;
                findings.baseline_identical += identical;
                const hso_render_desc scene = scene_desc(v, parallel, shade_for(kind), o.step);
                const bool same_scene = w1 == o.size && h1 == o.size &&
                                        differing_floats(new_px, bench_render(engine.get(), scene, o.size)) == 0;
                ++findings.images_compared;
                findings.images_identical += same_scene;
                const double old_median = median_of(old_ms), new_median = median_of(new_ms);
                const double ratio = old_median / new_median;
                findings.baseline_over_new.push_back(ratio);
                results.push_back(SceneResult{kind, projection, ratio, identical});
                const double per_sample = ns_per_core(new_median, o.workers, counted.samples);
                const double per_hit = ns_per_core(new_median, o.workers, counted.rays_hit);
                (shade_for(kind) ? findings.opaque_ns_per_ray_hit : findings.translucent_ns_per_sample)
                    .push_back(shade_for(kind) ? per_hit : per_sample);
                scenes.add({text_cell(name), text_cell(kind), text_cell(projection), number_cell(old_median, 1),
                            number_cell(new_median, 1), ratio_cell(ratio), bool_cell(identical), bool_cell(same_scene),
                            number_cell(per_sample, 1), number_cell(per_hit, 1),
                            number_cell(counted.runs > 0 ? counted.samples / counted.runs : std::nan(""), 1),
                            number_cell(counted.rays_hit > 0 ? counted.node_visits / counted.rays_hit : std::nan(""), 1)});
                // How the frame follows the step, before and after: translucent, perspective.
                if (shade_for(kind) || parallel) continue;
                double step1_ms = 0.0;
                for (const double step : {1.0, 2.0, 4.0}) {
                    BenchOptions step_o = o;
                    step_o.step = step;
                    std::vector<std::string> old_step = scene_args(step_o, bd, kind, parallel, old_image);
                    old_step.insert(old_step.end(), old_extra.begin(), old_extra.end());
                    std::vector<std::string> new_step = scene_args(step_o, bd, kind, parallel, new_image);
                    new_step.insert(new_step.end(), extra.begin(), extra.end());
                    std::vector<double> before, after;
                    RenderProcess b{}, a{};
                    for (uint32_t round = 0; round < o.baseline_rounds; ++round) {
                        b = run_render_process(o.baseline_render, old_step);
                        a = run_render_process(render, new_step);
                        before.push_back(b.render_median_ms);
                        after.push_back(a.render_median_ms);
                    }
                    const double ms_b = median_of(before), ms_a = median_of(after);
                    if (step == 1.0) step1_ms = ms_a;
                    if (step == 4.0) findings.step4_over_step1.push_back(ms_a / step1_ms);
                    const auto per_hit = [](const RenderProcess &p, double v) {
                        return p.rays_hit > 0 ? v / p.rays_hit : std::nan("");
                    };
                    scaling.add({text_cell(name), text_cell(kind), general_cell(step), number_cell(ms_b, 1),
                                 number_cell(ms_a, 1), ratio_cell(ms_b / ms_a),
                                 number_cell(ns_per_core(ms_b, o.workers, b.rays_hit), 1),
                                 number_cell(ns_per_core(ms_a, o.workers, a.rays_hit), 1),
                                 number_cell(per_hit(b, b.node_visits), 1), number_cell(per_hit(a, a.node_visits), 1),
                                 percent_cell(ms_a / step1_ms)});
                }
            }
        }
    }

    Table summary{"baseline_summary", {"scenes", "count", label + " / this build", "min", "max", "identical"}};
    auto add_group = [&](const std::string &what, auto &&keep) {
        std::vector<double> r;
        uint64_t same = 0;
        for (const SceneResult &s : results)
            if (keep(s)) {
                r.push_back(s.ratio);
                same += s.identical;
            }
        if (r.empty()) return;
        summary.add({text_cell(what), count_cell(r.size()), ratio_cell(geomean_of(r)), ratio_cell(min_of(r)),
                     ratio_cell(max_of(r)), text_cell(std::to_string(same) + " of " + std::to_string(r.size()))});
    };
    add_group("all", [](const SceneResult &) { return true; });
    for (const std::string &kind : o.tfs) add_group(kind, [&](const SceneResult &s) { return s.kind == kind; });
    for (const std::string &p : o.projections) add_group(p, [&](const SceneResult &s) { return s.projection == p; });

    std::string levels;
    for (const std::string &l : levels_seen) levels += (levels.empty() ? "" : ", ") + l;
    std::string shown_args;
    for (const std::string &a : scene_args(o, *find_bench_dataset(o.datasets.front()), o.tfs.front(),
                                           o.projections.front() == "parallel", "OUT.exr"))
        shown_args += " " + a;
    sec.paragraphs.push_back(
        "`" + o.baseline_render + "` (" + label + ") against `" + render + "` (this build; SIMD level " + levels +
        "), each scene of the paper section rendered by both as separate processes with the same arguments, e.g. `" +
        shown_args.substr(1) + "` (this build also gets `" + join_words(extra) + "`)" +
        ". Each process renders " + std::to_string(o.frames) + " frames and reports their median "
        "(`timings_ms.render_median`: the hso_render call alone, without loading or octree build); "
        + std::to_string(o.baseline_rounds) + " processes of each per scene, old and new alternating (old first in "
        "even rounds), and the table gives the median over them. `identical` compares the two processes' float "
        "EXR images bit for bit; `this build = bench render` compares this build's with hso-bench's own render of the "
        "scene, which shows the arguments describe the scene the paper section renders. This build's cost per core "
        "is its median time x " + std::to_string(o.workers) + " workers over the work its last process counted: "
        "per composited sample (`stats.samples`) and per ray that hits the volume (`stats.rays_hit`).");
    sec.paragraphs.push_back(
        "How the frame follows the step (`baseline_steps`): each translucent scene in perspective at steps 1, 2 "
        "and 4, the same arguments otherwise, " + std::to_string(o.baseline_rounds) +
        " processes of each build per step, alternating, medians; node visits per ray that hits the volume from "
        "each build's last process.");
    sec.tables = {summary, scenes, scaling};
    report.sections.push_back(sec);
}

}  // namespace hso_bench
