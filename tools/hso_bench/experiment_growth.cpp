// Cost growth with resolution: one scene on a volume resampled (trilinearly) to 1x, 2x, 4x its
// linear resolution, same world size and camera: build times, memory and render times.
#include <cstdio>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "methods.h"
#include "resample.h"
#include "scene.h"

namespace hso_bench {

void run_growth(const BenchOptions &o, DatasetCache &data, Report &report, Findings &) {
    std::vector<Method> methods;
    for (Method m : selected_methods(o))
        if (!uses_templates(m)) methods.push_back(m);   // exact leaps stand for the octree methods here
    std::string factors;
    for (uint32_t f : o.growth_factors) factors += (factors.empty() ? "" : ", ") + std::to_string(f) + "x";
    Section sec;
    sec.title = "Cost growth with resolution";
    sec.paragraphs.push_back(
        "Each dataset resampled trilinearly to " + factors + " its linear resolution (spacing divided by the "
        "factor, so the object and the camera stay the same; the step stays " + general_cell(o.step).text +
        " reference voxels, so samples per ray grow with the factor). 4x of a 256^3 uint8 volume would be 1 GiB, "
        "so this uses small datasets (default: hydrogen, 128^3, whose 4x is 512^3 = 128 MiB). Translucent "
        "transfer function, perspective, " + std::to_string(o.size) + "x" + std::to_string(o.size) + ", " +
        std::to_string(o.workers) + " workers; builds are single measurements.");
    Table builds{"growth_build", {"dataset", "factor", "dims", "C bytes", "H bytes", "DM bytes", "C build ms",
                                  "H build ms", "DM rebuild ms"}};
    const std::string first = o.growth_factors.empty() ? "1" : std::to_string(o.growth_factors.front());
    Table renders{"growth_render", {"dataset", "factor", "method", "median ms", "samples/ray", "time / " + first + "x"}};
    for (const std::string &name : o.growth_datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &original = data.get(name);
        const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, "translucent"));
        const hso_transfer_function_desc tfd = tf.desc();
        std::vector<double> base_ms(methods.size(), 0.0);
        for (uint32_t factor : o.growth_factors) {
            std::fprintf(stderr, "growth: %s %ux\n", name.c_str(), factor);
            const hso_tools::VolumeFile v = upsample(original, factor);
            hso_tools::EngineSession engine(v, o.workers, 0, true, o.simd);
            hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
            const hso_engine_info info = engine.info();
            const hso_memory_requirements &req = engine.requirements();
            builds.add({text_cell(name), text_cell(std::to_string(factor) + "x"),
                        text_cell(std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2])),
                        count_cell(req.octree_bytes), count_cell(req.half_skewed_bytes), count_cell(req.distance_map_bytes),
                        number_cell(double(info.octree_build_ns) * 1e-6, 1), number_cell(double(info.half_skewed_build_ns) * 1e-6, 1),
                        number_cell(double(info.distance_map_ns) * 1e-6, 1)});
            std::vector<Variant> variants;
            for (Method m : methods) variants.push_back(Variant{engine.get(), m});
            const std::vector<Measurement> ms =
                measure(variants, scene_desc(v, false, shade_for("translucent"), o.step), o.size, o.warmup, o.frames);
            for (size_t i = 0; i < methods.size(); ++i) {
                if (factor == o.growth_factors.front()) base_ms[i] = ms[i].median_ms;
                renders.add({text_cell(name), text_cell(std::to_string(factor) + "x"), text_cell(method_name(methods[i])),
                             number_cell(ms[i].median_ms, 1),
                             number_cell(double(ms[i].stats.samples) / double(ms[i].stats.rays), 1),
                             ratio_cell(ms[i].median_ms / base_ms[i])});
            }
        }
    }
    sec.tables = {builds, renders};
    report.sections.push_back(sec);
}

}  // namespace hso_bench
