// hso-bench's command line: which sections, datasets, methods and steps to run, and where the
// report goes. --quick swaps in a small subset of everything (see options.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace hso_bench {

struct BenchOptions {
    std::string data_dir;          // the shared datasets
    std::string tf_dir;            // the benchmark's transfer functions (NAME-translucent.tf ...)
    std::string out_dir;           // empty: print the markdown only
    std::string doc_path;          // a markdown file whose generated block is replaced
    std::vector<std::string> sections;      // paper, levels, baseline, error, knobs, peers, analytic, scaling, growth
    std::vector<std::string> datasets;      // short names: engine, bonsai, ..., hydrogen
    std::vector<std::string> methods;       // none, octree, half-skewed, distance-map, oracle
    std::vector<std::string> leaps;         // template, exact
    std::vector<std::string> tfs;           // translucent, opaque
    std::vector<std::string> projections;   // perspective, parallel
    std::vector<std::string> error_datasets;
    std::vector<std::string> error_tfs;
    std::vector<std::string> scaling_datasets;
    std::vector<std::string> growth_datasets;
    std::vector<std::string> knob_datasets;
    std::vector<std::string> peers;         // vtk, volpack
    std::vector<std::string> peer_datasets;
    std::vector<std::string> peer_mappers;  // fixed-point, gpu (the GPU mapper on Mesa: reference only)
    bool peers_asked = false;               // --peers or --sections peers given: a missing peer is an error
    std::vector<double> volpack_steps;      // hso's steps searched for VolPack's error
    std::vector<double> steps;              // speed against error
    std::vector<uint32_t> growth_factors;
    double step = 0.5;                      // the paper experiment's step
    double reference_step = 1.0 / 32;       // the error reference (unaccelerated)
    double check_step = 1.0 / 16;           // compared with the reference to show it has converged; 0: skip
    uint32_t size = 512;                    // image width = height
    uint32_t frames = 5, warmup = 1;
    uint32_t error_frames = 3;              // per step in the speed-against-error section
    uint32_t workers = 2;
    uint32_t build_repeats = 3;             // engine creations timed per dataset
    uint32_t tf_repeats = 3;                // transfer-function updates timed per dataset and tf
    hso_simd simd = HSO_SIMD_AUTO;          // every engine but the levels section's (it runs them all)
    std::string baseline_render;            // an older build's hso-render; empty: baseline is skipped
    std::string baseline_label = "e27184b"; // what the report calls it
    std::string render;                     // this build's hso-render; empty: the one beside hso-bench
    uint32_t baseline_rounds = 3;           // old and new processes per scene, alternating
    double peer_reference_step = 0.125;     // each renderer's converged image
    uint32_t peer_rounds = 2;               // hso and VTK rounds per scene, alternating
    uint32_t peer_timeout = 900;            // seconds one VTK process may take
    uint32_t knob_rounds = 3;               // knobs: rounds of every configuration, alternating
    bool quick = false;
    bool histogram = false;                 // print histogram summaries and exit
    std::string command_line;
};

// Throws hso_tools::UsageError on a bad command line; exits 0 after --help.
BenchOptions parse_options(int argc, char **argv);

bool has(const std::vector<std::string> &list, const std::string &item);

// Every section, in the order they run and appear in the report.
const std::vector<std::string> &all_sections();

}  // namespace hso_bench
