// Lim & Shin's experiment, redone: per dataset the structures (build time, memory), per
// transfer function the update cost (tables; the distance map's rebuild), per scene (dataset x
// transfer function x projection) every method's render time, counters and bit identity.
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "image_metrics.h"
#include "methods.h"
#include "scene.h"
#include "stats.h"

namespace hso_bench {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double per_ray(uint64_t v, const hso_render_stats &s) { return s.rays ? double(v) / double(s.rays) : kNaN; }

// Median ms of method m in a measured scene, NaN if it was not run.
double time_of(const std::vector<Method> &methods, const std::vector<Measurement> &ms, Method m) {
    for (size_t i = 0; i < methods.size(); ++i)
        if (methods[i] == m) return ms[i].median_ms;
    return kNaN;
}

struct BuildTimes {
    double octree_ms, skewed_ms;               // medians of the re-creations
    double first_octree_ms, first_skewed_ms;   // the engine's creation on a fresh block
};

// C and H build times: the engine's own creation (on a block no engine had touched: its builds
// pay the block's first-touch page faults), then the median of `repeats` re-creations in the
// same block (engine.recreate()), which the distance map's rebuilds are compared with: they
// too run on memory an earlier build touched. Call before setting a transfer function.
BuildTimes time_builds(hso_tools::EngineSession &engine, uint32_t repeats) {
    const hso_engine_info first = engine.info();
    std::vector<double> c, h;
    for (uint32_t i = 0; i < repeats; ++i) {
        engine.recreate();
        const hso_engine_info info = engine.info();
        c.push_back(double(info.octree_build_ns) * 1e-6);
        h.push_back(double(info.half_skewed_build_ns) * 1e-6);
    }
    return BuildTimes{median_of(c), median_of(h), double(first.octree_build_ns) * 1e-6,
                      double(first.half_skewed_build_ns) * 1e-6};
}

std::string dims_text(const hso_tools::VolumeFile &v) {
    return std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2]);
}

}  // namespace

void run_paper_experiment(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings) {
    const std::vector<Method> methods = selected_methods(o);
    Section sec;
    sec.title = "The paper's experiment";
    sec.paragraphs.push_back(
        "Every dataset with both transfer functions (`tools/hso_bench/transfer_functions/`), perspective "
        "and parallel projection, " + std::to_string(o.size) + "x" + std::to_string(o.size) + ", step " +
        general_cell(o.step).text + ", " + std::to_string(o.workers) + " workers. Render times are the median "
        "and minimum of " + std::to_string(o.frames) + " frames after " + std::to_string(o.warmup) +
        " warm-up frame(s), all methods of a scene rendered round-robin. Per-ray counters divide by all rays "
        "of the image. `identical` compares the RGBA32F image with `none` bit for bit. Oracle columns divide "
        "by the oracle (the renderer taking only the samples that contribute, with no traversal).");
    Table structures{"structures", {"dataset", "dims", "C nodes", "H nodes", "H / C nodes", "C bytes", "H bytes",
                                    "H / C bytes", "template bytes",
                                    "DM bytes", "C build ms", "H build ms", "first C + H build ms", "engine bytes (no DM)",
                                    "engine bytes (DM)"}};
    Table updates{"transfer_function_updates", {"dataset", "tf", "tables ms", "DM rebuild ms", "DM / (C+H build)", "DM / H build"}};
    Table renders{"renders", {"dataset", "tf", "projection", "method", "median ms", "min ms", "samples/ray",
                              "node visits/ray", "level shifts/ray", "leaps/ray", "structure bytes", "time / oracle",
                              "samples / oracle", "identical"}};
    Table ratios{"scene_ratios", {"dataset", "tf", "projection", "octree / hs (template)", "octree / hs (exact)",
                                  "DM / hs (template)", "DM / hs (exact)", "hs template / oracle", "hs exact / oracle",
                                  "fastest"}};

    for (const std::string &name : o.datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        std::fprintf(stderr, "paper: %s\n", name.c_str());
        hso_tools::EngineSession engine(v, o.workers, 0, true, o.simd);
        const hso_memory_requirements &req = engine.requirements();
        const BuildTimes builds = time_builds(engine, o.build_repeats);
        const hso_engine_info info = engine.info();
        hso_memory_requirements plain{};
        {
            hso_engine_desc d{};
            d.volume.voxels = v.voxels();
            d.volume.type = v.type;
            for (int a = 0; a < 3; ++a) d.volume.dims[a] = v.dims[a], d.volume.spacing[a] = v.spacing[a];
            d.worker_count = o.workers;
            d.simd = o.simd;
            hso_tools::check(hso_engine_memory_requirements(&d, &plain), "memory requirements");
        }
        const double h_over_c = double(req.half_skewed_bytes) / double(req.octree_bytes);
        const double h_over_c_nodes = double(info.half_skewed_nodes) / double(info.octree_nodes);
        findings.h_over_c_memory.push_back(h_over_c);
        findings.h_over_c_nodes.push_back(h_over_c_nodes);
        structures.add({text_cell(name), text_cell(dims_text(v)), count_cell(info.octree_nodes),
                        count_cell(info.half_skewed_nodes), percent_cell(h_over_c_nodes), count_cell(req.octree_bytes),
                        count_cell(req.half_skewed_bytes),
                        percent_cell(h_over_c), count_cell(req.template_bytes), count_cell(req.distance_map_bytes),
                        number_cell(builds.octree_ms, 2), number_cell(builds.skewed_ms, 2),
                        number_cell(builds.first_octree_ms + builds.first_skewed_ms, 2), count_cell(plain.size),
                        count_cell(req.size)});

        for (const std::string &kind : o.tfs) {
            const hso_tools::TransferTable table = load_table(transfer_function_path(o.tf_dir, bd, kind));
            const hso_transfer_function_desc tfd = table.desc();
            std::vector<double> tables_ms, dm_ms;
            for (uint32_t r = 0; r < o.tf_repeats; ++r) {
                hso_tools::check(hso_engine_set_transfer_function(engine.get(), &tfd), "transfer function");
                const hso_engine_info after = engine.info();
                tables_ms.push_back(double(after.transfer_function_ns) * 1e-6);
                dm_ms.push_back(double(after.distance_map_ns) * 1e-6);
            }
            const double dm = median_of(dm_ms);
            const double dm_over_ch = dm / (builds.octree_ms + builds.skewed_ms), dm_over_h = dm / builds.skewed_ms;
            findings.dm_over_structure_build.push_back(dm_over_ch);
            findings.dm_over_h_build.push_back(dm_over_h);
            updates.add({text_cell(name), text_cell(kind), number_cell(median_of(tables_ms), 3), number_cell(dm, 1),
                         ratio_cell(dm_over_ch), ratio_cell(dm_over_h)});

            for (const std::string &projection : o.projections) {
                const hso_render_desc scene = scene_desc(v, projection == "parallel", shade_for(kind), o.step);
                std::vector<Variant> variants;
                for (Method m : methods) variants.push_back(Variant{engine.get(), m});
                const std::vector<Measurement> ms = measure(variants, scene, o.size, o.warmup, o.frames);
                const Measurement *oracle = nullptr;
                for (size_t i = 0; i < methods.size(); ++i)
                    if (methods[i] == Method::Oracle) oracle = &ms[i];
                double fastest_ms = INFINITY;
                std::string fastest;
                for (size_t i = 0; i < methods.size(); ++i) {
                    const Measurement &m = ms[i];
                    const bool identical = differing_floats(m.image, ms[0].image) == 0;
                    if (i > 0) {
                        ++findings.images_compared;
                        findings.images_identical += identical;
                    }
                    if (methods[i] != Method::Oracle && m.median_ms < fastest_ms) {
                        fastest_ms = m.median_ms;
                        fastest = method_name(methods[i]);
                    }
                    const uint64_t bytes = methods[i] == Method::Oracle ? m.oracle_bytes : structure_bytes(methods[i], req);
                    renders.add({text_cell(name), text_cell(kind), text_cell(projection), text_cell(method_name(methods[i])),
                                 number_cell(m.median_ms, 1), number_cell(m.min_ms, 1),
                                 number_cell(per_ray(m.stats.samples, m.stats), 1),
                                 number_cell(per_ray(m.stats.node_visits, m.stats), 1),
                                 number_cell(per_ray(m.stats.level_shifts_down + m.stats.level_shifts_up, m.stats), 1),
                                 number_cell(per_ray(m.stats.leaps, m.stats), 1), count_cell(bytes),
                                 ratio_cell(oracle ? m.median_ms / oracle->median_ms : kNaN),
                                 ratio_cell(oracle && oracle->stats.samples ? double(m.stats.samples) / double(oracle->stats.samples) : kNaN),
                                 bool_cell(identical)});
                }
                SceneRatios r;
                r.dataset = name;
                r.in_paper = bd.in_paper;
                const double hs_t = time_of(methods, ms, Method::HalfSkewedTemplate);
                const double hs_e = time_of(methods, ms, Method::HalfSkewedExact);
                const double dm_t = time_of(methods, ms, Method::DistanceMap);
                const double or_t = time_of(methods, ms, Method::Oracle);
                r.octree_over_hs_template = time_of(methods, ms, Method::OctreeTemplate) / hs_t;
                r.octree_over_hs_exact = time_of(methods, ms, Method::OctreeExact) / hs_e;
                r.dm_over_hs_template = dm_t / hs_t;
                r.dm_over_hs_exact = dm_t / hs_e;
                r.hs_template_over_oracle = hs_t / or_t;
                r.hs_exact_over_oracle = hs_e / or_t;
                findings.scenes.push_back(r);
                ratios.add({text_cell(name), text_cell(kind), text_cell(projection), ratio_cell(r.octree_over_hs_template),
                            ratio_cell(r.octree_over_hs_exact), ratio_cell(r.dm_over_hs_template),
                            ratio_cell(r.dm_over_hs_exact), ratio_cell(r.hs_template_over_oracle),
                            ratio_cell(r.hs_exact_over_oracle), text_cell(fastest)});
            }
        }
    }

    // The paper's ratios side by side with ours (geometric means over scenes or datasets).
    Table paper{"paper_ratios", {"ratio", "paper", "ours: paper's datasets", "ours: all datasets", "ours: min", "ours: max"}};
    auto collect = [&](double SceneRatios::*field, bool paper_only) {
        std::vector<double> v;
        for (const SceneRatios &s : findings.scenes)
            if ((!paper_only || s.in_paper) && std::isfinite(s.*field)) v.push_back(s.*field);
        return v;
    };
    auto scene_row = [&](const char *what, const char *paper_value, double SceneRatios::*field) {
        const std::vector<double> p = collect(field, true), all = collect(field, false);
        paper.add({text_cell(what), text_cell(paper_value), ratio_cell(geomean_of(p)), ratio_cell(geomean_of(all)),
                   ratio_cell(min_of(all)), ratio_cell(max_of(all))});
    };
    scene_row("octree time / half-skewed time (template leaps)", "1.31x", &SceneRatios::octree_over_hs_template);
    scene_row("octree time / half-skewed time (exact leaps)", "1.31x", &SceneRatios::octree_over_hs_exact);
    scene_row("distance-map time / half-skewed time (template leaps)", "0.88x", &SceneRatios::dm_over_hs_template);
    scene_row("distance-map time / half-skewed time (exact leaps)", "0.88x", &SceneRatios::dm_over_hs_exact);
    paper.add({text_cell("distance-map rebuild / (C + H) build"), text_cell("~70x"),
               text_cell("-"), ratio_cell(geomean_of(findings.dm_over_structure_build)),
               ratio_cell(min_of(findings.dm_over_structure_build)), ratio_cell(max_of(findings.dm_over_structure_build))});
    paper.add({text_cell("distance-map rebuild / H build"), text_cell("-"), text_cell("-"),
               ratio_cell(geomean_of(findings.dm_over_h_build)), ratio_cell(min_of(findings.dm_over_h_build)),
               ratio_cell(max_of(findings.dm_over_h_build))});
    paper.add({text_cell("H memory / C memory (bytes)"), text_cell("12.5%"), text_cell("-"),
               percent_cell(geomean_of(findings.h_over_c_memory)), percent_cell(min_of(findings.h_over_c_memory)),
               percent_cell(max_of(findings.h_over_c_memory))});
    paper.add({text_cell("H nodes / C nodes"), text_cell("12.5%"), text_cell("-"),
               percent_cell(geomean_of(findings.h_over_c_nodes)), percent_cell(min_of(findings.h_over_c_nodes)),
               percent_cell(max_of(findings.h_over_c_nodes))});
    sec.paragraphs.push_back(
        "Speed ratios are time of the other method / time of half-skewed (above 1: half-skewed is faster), as "
        "geometric means over scenes; the paper's datasets are engine, bonsai, aneurism, teapot and cthead. "
        "Build times (the C build includes the value-range scan) are medians of " +
        std::to_string(o.build_repeats) + " re-creations of the engine in its own block, so that, like the "
        "distance-map rebuilds (medians of " + std::to_string(o.tf_repeats) + " transfer-function updates), they "
        "run on memory an earlier build touched; *first C + H build ms* is the engine's first creation on a "
        "fresh block, whose builds also pay the block's first-touch page faults.");
    sec.tables = {paper, ratios, structures, updates, renders};
    report.sections.push_back(sec);
}

}  // namespace hso_bench
