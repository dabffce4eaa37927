// Speed against error: per dataset, a reference rendered unaccelerated at a very fine step
// (and a coarser check step, to show it has converged), then each step per method: render
// time against RMSE, max abs error and PSNR versus the reference, one plot per dataset.
#include <cmath>
#include <cstdio>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "plot.h"
#include "scene.h"

namespace hso_bench {
namespace {

std::string step_text(double s) {
    // 1/16 reads better than 0.0625 for the fine steps.
    if (s < 0.25 && std::fabs(1.0 / s - std::round(1.0 / s)) < 1e-9) return "1/" + std::to_string(int(std::round(1.0 / s)));
    return general_cell(s).text;
}

}  // namespace

void run_speed_error(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    const std::vector<Method> methods = selected_methods(o);
    Section sec;
    sec.title = "Speed against error";
    sec.paragraphs.push_back(
        "Reference: `none` at step " + step_text(o.reference_step) + " (perspective, " + std::to_string(o.size) + "x" +
        std::to_string(o.size) + "). Convergence: " +
        (o.check_step > 0 ? "the same at step " + step_text(o.check_step) + " against it; sampling error is first "
                            "order in the step, so the reference's own error is roughly " +
                                general_cell(o.reference_step / (o.check_step - o.reference_step)).text +
                                "x that difference"
                          : std::string("not checked")) +
        ". Errors are over all four premultiplied RGBA32F channels of every pixel (PSNR with peak 1). "
        "Every accelerator gives the `none` image bit for bit, so at a step all methods share one error and "
        "differ only in time (the median of " + std::to_string(o.error_frames) + " frames per step); each plot shows "
        "time against RMSE, one curve per method, one point per step.");
    Table convergence{"reference_convergence", {"dataset", "tf", "reference step", "check step", "RMSE", "max abs",
                                                "PSNR dB", "reference ms", "check ms"}};
    Table table{"speed_error", {"dataset", "tf", "step", "method", "median ms", "samples/ray", "RMSE", "max abs",
                                "PSNR dB", "identical"}};
    for (const std::string &name : o.error_datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession engine(v, o.workers, 0, true, o.simd);
        for (const std::string &kind : o.error_tfs) {
            std::fprintf(stderr, "error: %s %s\n", name.c_str(), kind.c_str());
            const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, kind));
            const hso_transfer_function_desc tfd = tf.desc();
            hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
            const std::vector<Variant> reference_only{Variant{engine.get(), Method::None}};
            const std::vector<Measurement> ref =
                measure(reference_only, scene_desc(v, false, shade_for(kind), o.reference_step), o.size, 0, 1);
            if (o.check_step > 0) {
                const std::vector<Measurement> check =
                    measure(reference_only, scene_desc(v, false, shade_for(kind), o.check_step), o.size, 0, 1);
                const ImageError e = image_error(check[0].image, ref[0].image);
                convergence.add({text_cell(name), text_cell(kind), text_cell(step_text(o.reference_step)),
                                 text_cell(step_text(o.check_step)), number_cell(e.rmse, 6), number_cell(e.max_abs, 5),
                                 number_cell(e.psnr, 1), number_cell(ref[0].median_ms, 0), number_cell(check[0].median_ms, 0)});
            }
            std::vector<Series> series(methods.size());
            for (size_t i = 0; i < methods.size(); ++i) series[i].name = method_name(methods[i]);
            for (double step : o.steps) {
                std::vector<Variant> variants;
                for (Method m : methods) variants.push_back(Variant{engine.get(), m});
                const std::vector<Measurement> ms =
                    measure(variants, scene_desc(v, false, shade_for(kind), step), o.size, o.warmup, o.error_frames);
                for (size_t i = 0; i < methods.size(); ++i) {
                    const ImageError e = image_error(ms[i].image, ref[0].image);
                    const bool identical = differing_floats(ms[i].image, ms[0].image) == 0;
                    if (i > 0) {
                        ++findings.images_compared;
                        findings.images_identical += identical;
                    }
                    table.add({text_cell(name), text_cell(kind), text_cell(step_text(step)), text_cell(method_name(methods[i])),
                               number_cell(ms[i].median_ms, 1),
                               number_cell(double(ms[i].stats.samples) / double(ms[i].stats.rays), 1),
                               number_cell(e.rmse, 6), number_cell(e.max_abs, 5), number_cell(e.psnr, 1),
                               bool_cell(identical)});
                    series[i].x.push_back(e.rmse);
                    series[i].y.push_back(ms[i].median_ms);
                    series[i].labels.push_back("step " + step_text(step));
                }
            }
            if (!o.out_dir.empty()) {
                const std::string file = "speed_error_" + name + "_" + kind + ".png";
                PlotSpec spec;
                spec.title = name + " (" + kind + "): render time against error";
                spec.x_label = "RMSE against the step " + step_text(o.reference_step) + " reference (RGBA32F)";
                spec.y_label = "median render ms";
                const std::string problem = write_plot(o.out_dir + "/" + file, spec, series);
                if (!problem.empty()) std::fprintf(stderr, "hso-bench: plot %s\n", problem.c_str());
                sec.plots.push_back(Plot{file, name + " " + kind + ": time against RMSE"});
            }
        }
    }
    if (!convergence.rows.empty()) sec.tables.push_back(convergence);
    sec.tables.push_back(table);
    report.sections.push_back(sec);
}

}  // namespace hso_bench
