// The SIMD levels: every dataset's translucent scene (perspective) rendered by one engine per
// level the CPU has, round-robin: `none` (dense sampling, where the level matters most) and the
// exact-leap accelerators, then each accelerator's traversal alone (the oracle library's
// traversal passes), so a render splits into ray set-up, traversal and sampling per level.
#include <cstdio>
#include <limits>
#include <memory>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "scene.h"
#include "simd_support.h"
#include "stats.h"
#include "traversal_timing.h"

namespace hso_bench {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// `none` first, then the --methods accelerators with exact leaps (the default leap; templates
// change the traversal, not the sampling).
std::vector<Method> level_methods(const BenchOptions &o) {
    std::vector<Method> out{Method::None};
    if (has(o.methods, "octree")) out.push_back(Method::OctreeExact);
    if (has(o.methods, "half-skewed")) out.push_back(Method::HalfSkewedExact);
    if (has(o.methods, "distance-map")) out.push_back(Method::DistanceMap);
    return out;
}

// Per core: wall ns x workers / count (the workers share the rays evenly).
double ns_per(double ms, uint32_t workers, uint64_t count) {
    return count ? ms * 1e6 * double(workers) / double(count) : kNaN;
}

// Per level, what the summary's geometric means are taken over (one value per dataset).
struct LevelSummary {
    std::vector<double> none_speedup, ns_per_sample, default_speedup, default_traversal_ns;
};

}  // namespace

void run_levels(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    const SimdSupport support = simd_support();
    const std::vector<hso_simd> &levels = support.levels;   // scalar first
    const std::vector<Method> methods = level_methods(o);
    const bool has_default = has(o.methods, "octree");
    const bool needs_map = has(o.methods, "distance-map");
    Section sec;
    sec.title = "SIMD levels";
    sec.paragraphs.push_back(
        "Every level this CPU has (" + simd_level_list(support) + "), each its own engine, on every dataset's "
        "translucent transfer function in perspective (the paper section's camera), " + std::to_string(o.size) + "x" +
        std::to_string(o.size) + ", step " + general_cell(o.step).text + ", " + std::to_string(o.workers) +
        " workers; all levels and methods of a dataset rendered round-robin, median of " + std::to_string(o.frames) +
        " frames after " + std::to_string(o.warmup) + " warm-up. `ns/sample/core` is `none`'s wall time x workers / "
        "samples (every lattice point up to termination is sampled and composited). Speed-ups divide the scalar "
        "level's time by the level's. `identical`: every image of the level equals the scalar level's `none` image "
        "bit for bit.");
    sec.paragraphs.push_back(
        "Traversal alone (`engine/oracle/oracle.h`): the set-up pass runs `make_ray` for every pixel and nothing "
        "else; the traversal pass runs `make_ray` and the accelerator's own source of runs, stopping each ray at the "
        "lattice point where a real `none` render of the same engine terminated it, with no sampling. Figures are "
        "per core (wall ns x workers / rays, all " + std::to_string(o.size * o.size) + " rays of the image, misses "
        "included) and medians over the same rounds; `traversal ns/ray` is the traversal pass minus the set-up pass. "
        "`counters equal` checks that the traversal pass counted exactly what the real render counted (runs, node "
        "visits, leaps, samples, terminations...), so it stopped every ray where the render did.");
    Table per_level{"levels", {"dataset", "level", "lanes", "none median ms", "none min ms", "samples/ray",
                               "none ns/sample/core", "none speed-up", "octree/exact median ms",
                               "octree/exact speed-up", "identical"}};
    Table traversal{"traversal", {"dataset", "level", "method", "render ns/ray", "set-up ns/ray",
                                  "set-up + traversal ns/ray", "traversal ns/ray", "traversal / render",
                                  "runs/ray", "counters equal"}};
    std::vector<LevelSummary> summary(levels.size());
    if (levels.size() > 1) findings.widest_level = hso_tools::simd_name(levels.back());

    for (const std::string &name : o.datasets) {
        std::fprintf(stderr, "levels: %s\n", name.c_str());
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, "translucent"));
        const hso_transfer_function_desc tfd = tf.desc();
        std::vector<std::unique_ptr<hso_tools::EngineSession>> engines;
        std::vector<Variant> variants;
        for (hso_simd level : levels) {
            engines.push_back(std::make_unique<hso_tools::EngineSession>(v, o.workers, 0, needs_map, level));
            hso_tools::check(hso_engine_set_transfer_function(engines.back()->get(), &tfd), "transfer function");
            for (Method m : methods) variants.push_back(Variant{engines.back()->get(), m});
        }
        const hso_render_desc scene = scene_desc(v, false, shade_for("translucent"), o.step);
        const std::vector<Measurement> ms = measure(variants, scene, o.size, o.warmup, o.frames);
        const std::vector<TraversalMeasurement> tv = measure_traversal(variants, scene, o.size, o.warmup, o.frames);
        const size_t per = methods.size();
        const Measurement &scalar_none = ms[0];
        const Measurement *scalar_default = has_default ? &ms[1] : nullptr;
        for (size_t l = 0; l < levels.size(); ++l) {
            const hso_engine_info info = engines[l]->info();
            const Measurement &none = ms[l * per];
            bool identical = true;
            for (size_t m = 0; m < per; ++m) {
                if (l == 0 && m == 0) continue;
                const bool same = differing_floats(ms[l * per + m].image, scalar_none.image) == 0;
                ++findings.images_compared;
                findings.images_identical += same;
                identical = identical && same;
            }
            const double rays = double(none.stats.rays);
            const double none_speedup = scalar_none.median_ms / none.median_ms;
            const double ns_sample = ns_per(none.median_ms, o.workers, none.stats.samples);
            const Measurement *dflt = has_default ? &ms[l * per + 1] : nullptr;
            const double default_speedup = dflt ? scalar_default->median_ms / dflt->median_ms : kNaN;
            summary[l].none_speedup.push_back(none_speedup);
            summary[l].ns_per_sample.push_back(ns_sample);
            if (dflt) summary[l].default_speedup.push_back(default_speedup);
            per_level.add({text_cell(name), text_cell(hso_tools::simd_name(info.simd)), count_cell(info.simd_lanes),
                           number_cell(none.median_ms, 1), number_cell(none.min_ms, 1),
                           number_cell(double(none.stats.samples) / rays, 1), number_cell(ns_sample, 2),
                           ratio_cell(none_speedup), number_cell(dflt ? dflt->median_ms : kNaN, 1),
                           ratio_cell(default_speedup), bool_cell(identical)});
            for (size_t m = 0; m < per; ++m) {
                const size_t i = l * per + m;
                const Measurement &r = ms[i];
                const TraversalMeasurement &t = tv[i];
                const uint64_t n = r.stats.rays;
                const double setup_ns = ns_per(t.setup_ms, o.workers, n);
                const double pass_ns = ns_per(t.traverse_ms, o.workers, n);
                const double render_ns = ns_per(r.median_ms, o.workers, n);
                const bool equal = same_counters(t.stats, r.stats);
                ++findings.traversals_checked;
                findings.traversals_matching += equal;
                if (methods[m] == Method::OctreeExact) summary[l].default_traversal_ns.push_back(pass_ns - setup_ns);
                traversal.add({text_cell(name), text_cell(hso_tools::simd_name(info.simd)),
                               text_cell(method_name(methods[m])), number_cell(render_ns, 1), number_cell(setup_ns, 1),
                               number_cell(pass_ns, 1), number_cell(pass_ns - setup_ns, 1),
                               percent_cell((pass_ns - setup_ns) / render_ns),
                               number_cell(double(t.stats.runs) / double(n), 2), bool_cell(equal)});
            }
        }
        if (levels.size() > 1) findings.none_scalar_over_widest.push_back(summary.back().none_speedup.back());
    }

    Table overall{"levels_summary", {"level", "none speed-up", "min", "max", "none ns/sample/core",
                                     "octree/exact speed-up", "octree/exact traversal ns/ray"}};
    for (size_t l = 0; l < levels.size(); ++l) {
        const LevelSummary &s = summary[l];
        overall.add({text_cell(hso_tools::simd_name(levels[l])), ratio_cell(geomean_of(s.none_speedup)),
                     ratio_cell(min_of(s.none_speedup)), ratio_cell(max_of(s.none_speedup)),
                     number_cell(geomean_of(s.ns_per_sample), 2), ratio_cell(geomean_of(s.default_speedup)),
                     number_cell(geomean_of(s.default_traversal_ns), 1)});
    }
    sec.paragraphs.push_back(
        "The summary's figures are geometric means over the datasets (a traversal difference lost in the set-up "
        "pass's noise, at or below zero, has none and shows as `-`).");
    sec.tables = {overall, per_level, traversal};
    report.sections.push_back(sec);
}

}  // namespace hso_bench
