// The benchmark's sections. Each runs its measurements, appends a report section and records
// the figures the targets are judged on (Findings).
#pragma once

#include <string>
#include <vector>

#include "datasets_bench.h"
#include "options.h"
#include "report.h"

namespace hso_bench {

// Per-scene speed ratios (time of the other method / time of half-skewed; NaN if not run).
struct SceneRatios {
    std::string dataset;
    bool in_paper = false;
    double octree_over_hs_template, octree_over_hs_exact;   // paper: 1.31
    double dm_over_hs_template, dm_over_hs_exact;           // paper: 0.88
    double hs_template_over_oracle, hs_exact_over_oracle;   // target: <= 1.5
};

struct Findings {
    std::vector<SceneRatios> scenes;
    std::vector<double> dm_over_structure_build;   // DM rebuild / (C + H build), per dataset x tf
    std::vector<double> dm_over_h_build;           // DM rebuild / H build
    std::vector<double> h_over_c_memory;           // bytes (hso_memory_requirements), per dataset
    std::vector<double> h_over_c_nodes;            // node counts (the paper's 12.5%), per dataset
    std::vector<double> two_over_one_worker;       // half-skewed render, per dataset
    uint64_t images_compared = 0, images_identical = 0;   // against HSO_ACCEL_NONE, bit for bit
    // levels: per dataset, `none` time at the scalar level / at the widest level the CPU has.
    std::vector<double> none_scalar_over_widest;
    std::string widest_level;                              // "avx512"; empty if only scalar ran
    // Traversal-only passes whose counters equal their real render's (every field but the clock).
    uint64_t traversals_checked = 0, traversals_matching = 0;
    // baseline: per scene, the older engine's render time / this build's (default accelerator),
    // and its images against this build's, bit for bit.
    std::string baseline_label;                            // "e27184b"
    std::vector<double> baseline_over_new;
    uint64_t baseline_compared = 0, baseline_identical = 0;
    // This build's cost in those scenes, per core (ms x workers): translucent scenes per
    // composited sample, opaque ones per ray that hits the volume; and translucent scenes'
    // time at step 4 / at step 1 (perspective).
    std::vector<double> translucent_ns_per_sample, opaque_ns_per_ray_hit, step4_over_step1;
    // peers: per scene, VTK fixed-point's time at step 1 / hso's time at the coarsest step
    // reaching VTK's step-1 error (mapper events; whole Render() call). peers_note: why not run.
    std::vector<double> vtk_over_hso_raycast, vtk_over_hso_frame;
    std::string peers_note;
    // peers, VolPack: per scene, VolPack's render time (one thread) / hso's time at the step
    // where its error reaches VolPack's, with one worker and with two. volpack_note: why not run.
    std::vector<double> volpack_over_hso_one, volpack_over_hso_two;
    std::string volpack_note;

    // Everything the exit status depends on: images, baseline images and traversal counters.
    bool all_exact() const {
        return images_compared == images_identical && baseline_compared == baseline_identical &&
               traversals_checked == traversals_matching;
    }
};

// The user's table: ms per 512x512 frame per dataset and transfer function, and VTK's.
void run_frames(const BenchOptions &o, DatasetCache &data, Report &report);
void run_paper_experiment(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_levels(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_baseline(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_speed_error(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_peers(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_volpack(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_analytic(const BenchOptions &o, Report &report, Findings &findings);
void run_scaling(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_growth(const BenchOptions &o, DatasetCache &data, Report &report, Findings &findings);
void run_knobs(const BenchOptions &o, DatasetCache &data, Report &report);

// The targets (issue 4's, the SIMD core's and the older engine's) against the findings, as a
// report section.
Section targets_section(const Findings &f);

}  // namespace hso_bench
