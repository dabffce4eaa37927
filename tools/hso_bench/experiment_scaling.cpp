// Scaling with workers: one worker against --workers (two, the design point) on each dataset,
// for the structure builds, the distance-map rebuild and the renders of one scene.
#include <cstdio>

#include "common/core/engine_session.h"
#include "cpu_pinning.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "scene.h"
#include "stats.h"

namespace hso_bench {

void run_scaling(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    const std::string many = std::to_string(o.workers) + " workers";
    // The one-worker engine on the fastest CPU (cpu_pinning.h): the speedup is then what the
    // second worker adds to the best one, not partly which CPU the first landed on.
    const std::vector<CpuSpeed> speeds = calibrate_cpus();
    const int cpu = fastest_cpu(speeds);
    Section sec;
    sec.title = "Scaling: 1 worker against " + many;
    sec.paragraphs.push_back(
        "The translucent transfer function, perspective, step " + general_cell(o.step).text + ", " +
        std::to_string(o.size) + "x" + std::to_string(o.size) + ". Both engines render round-robin (median of " +
        std::to_string(o.frames) + " frames); builds are single measurements at an engine's "
        "re-creation in its own block (its memory already touched, as the distance map's), the "
        "distance-map rebuild the median of " + std::to_string(o.tf_repeats) + " transfer-function updates. "
        "`identical` compares the two engines' images bit for bit. " +
        pinning_text(speeds, cpu, "The one-worker engine's renders") + " The builds and the rebuilds are not pinned.");
    Table renders{"scaling_render", {"dataset", "method", "1 worker ms", many + " ms", "speedup", "identical"}};
    Table builds{"scaling_build", {"dataset", "C build 1 worker ms", "C build " + many + " ms", "H build 1 worker ms",
                                   "H build " + many + " ms", "DM rebuild 1 worker ms", "DM rebuild " + many + " ms",
                                   "DM speedup"}};
    const Method shown[] = {Method::None, Method::HalfSkewedExact};
    for (const std::string &name : o.scaling_datasets) {
        std::fprintf(stderr, "scaling: %s\n", name.c_str());
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        hso_tools::EngineSession one(v, 1, 0, true, o.simd), two(v, o.workers, 0, true, o.simd);
        // The builds timed again in the same blocks (EngineSession::recreate): no first-touch page
        // faults, which serialise on the kernel and would cap the builds' scaling.
        one.recreate();
        two.recreate();
        const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, "translucent"));
        const hso_transfer_function_desc tfd = tf.desc();
        std::vector<double> dm1, dm2;
        for (uint32_t r = 0; r < o.tf_repeats; ++r) {
            hso_tools::check(hso_engine_set_transfer_function(one.get(), &tfd), "transfer function");
            hso_tools::check(hso_engine_set_transfer_function(two.get(), &tfd), "transfer function");
            dm1.push_back(double(one.info().distance_map_ns) * 1e-6);
            dm2.push_back(double(two.info().distance_map_ns) * 1e-6);
        }
        const hso_engine_info i1 = one.info(), i2 = two.info();
        builds.add({text_cell(name), number_cell(double(i1.octree_build_ns) * 1e-6, 2),
                    number_cell(double(i2.octree_build_ns) * 1e-6, 2), number_cell(double(i1.half_skewed_build_ns) * 1e-6, 2),
                    number_cell(double(i2.half_skewed_build_ns) * 1e-6, 2), number_cell(median_of(dm1), 1),
                    number_cell(median_of(dm2), 1), ratio_cell(median_of(dm1) / median_of(dm2))});
        std::vector<Variant> variants;
        for (Method m : shown) {
            variants.push_back(Variant{one.get(), m, cpu});
            variants.push_back(Variant{two.get(), m});
        }
        const std::vector<Measurement> ms =
            measure(variants, scene_desc(v, false, shade_for("translucent"), o.step), o.size, o.warmup, o.frames);
        for (size_t i = 0; i < ms.size(); i += 2) {
            const double speedup = ms[i].median_ms / ms[i + 1].median_ms;
            const bool identical = differing_floats(ms[i].image, ms[i + 1].image) == 0;
            ++findings.images_compared;
            findings.images_identical += identical;
            if (variants[i].method == Method::HalfSkewedExact) findings.two_over_one_worker.push_back(speedup);
            renders.add({text_cell(name), text_cell(method_name(variants[i].method)), number_cell(ms[i].median_ms, 1),
                         number_cell(ms[i + 1].median_ms, 1), ratio_cell(speedup), bool_cell(identical)});
        }
    }
    sec.tables = {renders, builds};
    report.sections.push_back(sec);
}

}  // namespace hso_bench
