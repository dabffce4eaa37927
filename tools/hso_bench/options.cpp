#include "options.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "common/core/cli.h"
#include "common/core/engine_session.h"
#include "datasets_bench.h"

using hso_tools::ArgReader;
using hso_tools::UsageError;

namespace hso_bench {
namespace {

const char *kUsage = R"(usage: hso-bench [options]

Redoes Lim & Shin's experiment on the shared datasets, measures every SIMD level (sampling and
traversal apart), an older build side by side and speed against error, and compares every
accelerator with the oracle (the best any empty-space skipper could do).

sections    --sections frames,paper,levels,baseline,error,knobs,peers,analytic,scaling,growth
                               (default: all; frames, the report's first table, is ms per
                               512x512 frame per dataset and transfer function, and VTK's
                               when it is installed; baseline needs --baseline-render and is
                               skipped without it; peers needs VTK and is skipped, with a
                               note, without it)
            --quick            a small subset of everything (under 2 minutes)
            --histogram        print each dataset's histogram summary (how the transfer
                               functions were chosen) and exit
data        --data DIR         the datasets (default: ../shared/data beside the checkout)
            --tf-dir DIR       the transfer functions (default: tools/hso_bench/transfer_functions)
            --datasets LIST    engine,bonsai,aneurism,teapot,cthead,lobster,tooth,hydrogen (all)
            --tfs LIST         translucent,opaque (both)
            --projections LIST perspective,parallel (both)
methods     --methods LIST     none,octree,half-skewed,distance-map,oracle (all; none is always
                               rendered: it is the reference every image must equal)
            --leaps LIST       template,exact (both; for octree and half-skewed)
rendering   --size N (512)  --step S (0.5)  --frames N (5)  --warmup N (1)  --workers N (2)
            --build-repeats N (3)  --tf-repeats N (3)
            --simd auto|scalar|avx2|avx512 (auto: the widest this CPU has) for every engine;
                               the levels section runs every level the CPU has regardless
baseline    --baseline-render PATH   an older build's hso-render (e.g. one built from commit
                               e27184b); each scene is rendered by it and by this build's
                               hso-render with the same arguments, processes alternating
            --baseline-label NAME (e27184b)  what the report calls that build
            --render PATH      this build's hso-render (default: the one beside hso-bench)
            --baseline-rounds N (3)  processes of each per scene (--frames frames each)
error       --steps LIST (2,1,0.5,0.25)  --reference-step S (0.03125)
            --check-step S (0.0625; 0 = skip: the coarser render compared with the reference
            to show it has converged)  --error-datasets LIST (all selected)
            --error-tfs LIST (translucent)  --error-frames N (3)
knobs       --knob-datasets LIST (all selected; --quick: hydrogen,tooth)
            --knob-rounds N (3; --quick: 2)  step, termination, jitter and pre-integration
                               fronts (time against RMSE vs plain step 1/16) on each dataset's
                               translucent, opaque and thin-shell scenes; every configuration
                               renders --error-frames frames per round, in turn
peers       --peers vtk,volpack (both)  VTK 9 (apt-get install python3-vtk9 xvfb) and VolPack
                               (apt-get install libvolpack1-dev, then build again) side by
                               side; asking for a peer that is missing here is an error
            --peer-datasets LIST (all selected)  --peer-mappers fixed-point,gpu (fixed-point;
                               --quick: both; the GPU mapper on llvmpipe is slow)
            --peer-reference-step S (0.125)  --peer-rounds N (2)  --peer-timeout SECONDS (900)
                               (uses --steps, --tfs, --size, --workers, --warmup, --error-frames)
            --volpack-steps LIST (8,4,2,1,0.5)  hso's steps in which VolPack's error is looked
                               for (VolPack: orthographic, unshaded, one thread; hso with one
                               worker and two; uses --frames, --tf-repeats)
scaling     --scaling-datasets LIST (all selected)
growth      --growth-datasets LIST (hydrogen)  --growth-factors LIST (1,2,4)
output      --out DIR          writes bench.md, *.csv, bench.json and the plots there
            --doc FILE         replaces the block between "<!-- hso-bench:begin -->" and
                               "<!-- hso-bench:end -->" in FILE with the generated markdown

Exit status: 0, 2 for a bad command line, 1 for other errors, 3 if any image differs from the
unaccelerated one, the baseline's image from this build's, or a traversal-only pass's counters
from its render's (the tables say which).

Regenerate docs/BENCHMARKS.md (20 to 30 minutes on two cores):
  hso-bench --out docs/bench --doc docs/BENCHMARKS.md --baseline-render PATH
)";

std::vector<std::string> split(const std::string &text) {
    std::vector<std::string> out;
    size_t at = 0;
    while (at <= text.size()) {
        const size_t comma = text.find(',', at);
        const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        if (!item.empty()) out.push_back(item);
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    return out;
}

std::vector<std::string> choices(const std::string &option, const std::string &text,
                                 const std::vector<std::string> &allowed) {
    std::vector<std::string> out = split(text);
    if (out.empty()) throw UsageError(option + ": give at least one value");
    for (const std::string &v : out)
        if (!has(allowed, v)) {
            std::string names;
            for (const std::string &a : allowed) names += (names.empty() ? "" : ",") + a;
            throw UsageError(option + ": '" + v + "' is not one of " + names);
        }
    return out;
}

std::vector<std::string> dataset_list(const std::string &option, const std::string &text) {
    std::vector<std::string> out;
    for (const std::string &name : split(text)) {
        const BenchDataset *d = find_bench_dataset(name);
        if (!d) throw UsageError(option + ": unknown dataset '" + name + "' (see --help)");
        out.push_back(d->short_name);
    }
    if (out.empty()) throw UsageError(option + ": give at least one dataset");
    return out;
}

std::vector<double> number_list(const std::string &option, const std::string &text, double lo, double hi) {
    std::vector<double> out;
    for (const std::string &v : split(text)) out.push_back(hso_tools::parse_number(v, option, lo, hi));
    if (out.empty()) throw UsageError(option + ": give at least one number");
    return out;
}

void apply_quick(BenchOptions &o, const std::vector<std::string> &given) {
    // Each part small: two datasets for the paper's experiment, one for the rest, 256x256.
    auto unless_given = [&](const char *option, auto &field, auto value) {
        if (!has(given, option)) field = value;
    };
    unless_given("--datasets", o.datasets, std::vector<std::string>{"engine", "hydrogen"});
    unless_given("--size", o.size, 256u);
    unless_given("--frames", o.frames, 3u);
    unless_given("--build-repeats", o.build_repeats, 1u);
    unless_given("--tf-repeats", o.tf_repeats, 1u);
    unless_given("--error-datasets", o.error_datasets, std::vector<std::string>{"hydrogen"});
    unless_given("--peer-datasets", o.peer_datasets, std::vector<std::string>{"hydrogen", "engine"});
    unless_given("--peer-rounds", o.peer_rounds, 1u);
    unless_given("--peer-mappers", o.peer_mappers, std::vector<std::string>{"fixed-point", "gpu"});
    unless_given("--knob-datasets", o.knob_datasets, std::vector<std::string>{"hydrogen", "tooth"});
    unless_given("--knob-rounds", o.knob_rounds, 2u);
    unless_given("--scaling-datasets", o.scaling_datasets, std::vector<std::string>{"engine", "hydrogen"});
    unless_given("--growth-factors", o.growth_factors, std::vector<uint32_t>{1, 2});
    unless_given("--baseline-rounds", o.baseline_rounds, 2u);
}

}  // namespace

const std::vector<std::string> &all_sections() {
    // Report order: the paper's experiment, then what the SIMD core and the older engine add.
    static const std::vector<std::string> names = {"frames", "paper", "levels", "baseline", "error", "knobs", "peers", "analytic", "scaling", "growth"};
    return names;
}

bool has(const std::vector<std::string> &list, const std::string &item) {
    return std::find(list.begin(), list.end(), item) != list.end();
}

BenchOptions parse_options(int argc, char **argv) {
    BenchOptions o;
    o.data_dir = HSO_BENCH_DATA_DIR;
    o.tf_dir = HSO_BENCH_TF_DIR;
    o.sections = all_sections();
    for (const BenchDataset &d : bench_datasets()) o.datasets.push_back(d.short_name);
    o.methods = {"none", "octree", "half-skewed", "distance-map", "oracle"};
    o.leaps = {"template", "exact"};
    o.tfs = {"translucent", "opaque"};
    o.projections = {"perspective", "parallel"};
    o.error_tfs = {"translucent"};
    o.growth_datasets = {"hydrogen"};
    o.peers = {"vtk", "volpack"};
    o.volpack_steps = {8, 4, 2, 1, 0.5};
    // The GPU mapper on llvmpipe takes minutes per scene at 512x512 (over an hour for the eight
    // datasets), so a full run has only the fixed-point peer unless asked; --quick has both.
    o.peer_mappers = {"fixed-point"};
    o.steps = {2, 1, 0.5, 0.25};
    o.growth_factors = {1, 2, 4};
    for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);

    std::vector<std::string> given;
    ArgReader r(argc, argv);
    std::string a;
    while (r.next(&a)) {
        given.push_back(a);
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (a == "--quick") o.quick = true;
        else if (a == "--histogram") o.histogram = true;
        else if (a == "--sections") {
            o.sections = choices(a, r.value(a), all_sections());
            o.peers_asked = o.peers_asked || has(o.sections, "peers");
        } else if (a == "--peers") {
            o.peers = choices(a, r.value(a), {"vtk", "volpack"});
            o.peers_asked = true;
        } else if (a == "--peer-datasets") o.peer_datasets = dataset_list(a, r.value(a));
        else if (a == "--peer-mappers") o.peer_mappers = choices(a, r.value(a), {"fixed-point", "gpu"});
        else if (a == "--peer-reference-step") o.peer_reference_step = r.number(a, 1.0 / 1024, 64);
        else if (a == "--peer-rounds") o.peer_rounds = r.integer(a, 1, 100);
        else if (a == "--peer-timeout") o.peer_timeout = r.integer(a, 10, 86400);
        else if (a == "--volpack-steps") o.volpack_steps = number_list(a, r.value(a), 1.0 / 1024, 64);
        else if (a == "--data") o.data_dir = r.value(a);
        else if (a == "--tf-dir") o.tf_dir = r.value(a);
        else if (a == "--out") o.out_dir = r.value(a);
        else if (a == "--doc") o.doc_path = r.value(a);
        else if (a == "--datasets") o.datasets = dataset_list(a, r.value(a));
        else if (a == "--error-datasets") o.error_datasets = dataset_list(a, r.value(a));
        else if (a == "--knob-datasets") o.knob_datasets = dataset_list(a, r.value(a));
        else if (a == "--knob-rounds") o.knob_rounds = r.integer(a, 1, 100);
        else if (a == "--scaling-datasets") o.scaling_datasets = dataset_list(a, r.value(a));
        else if (a == "--growth-datasets") o.growth_datasets = dataset_list(a, r.value(a));
        else if (a == "--methods")
            o.methods = choices(a, r.value(a), {"none", "octree", "half-skewed", "distance-map", "oracle"});
        else if (a == "--leaps") o.leaps = choices(a, r.value(a), {"template", "exact"});
        else if (a == "--tfs") o.tfs = choices(a, r.value(a), {"translucent", "opaque"});
        else if (a == "--error-tfs") o.error_tfs = choices(a, r.value(a), {"translucent", "opaque"});
        else if (a == "--projections") o.projections = choices(a, r.value(a), {"perspective", "parallel"});
        else if (a == "--steps") o.steps = number_list(a, r.value(a), 1.0 / 1024, 64);
        else if (a == "--growth-factors") {
            o.growth_factors.clear();
            for (double f : number_list(a, r.value(a), 1, 8)) {
                if (f != double(uint32_t(f))) throw UsageError("--growth-factors takes whole numbers");
                o.growth_factors.push_back(uint32_t(f));
            }
        } else if (a == "--step") o.step = r.number(a, 1.0 / 1024, 64);
        else if (a == "--reference-step") o.reference_step = r.number(a, 1.0 / 1024, 64);
        else if (a == "--check-step") {
            o.check_step = r.number(a, 0, 64);
            if (o.check_step != 0 && o.check_step < 1.0 / 1024)
                throw UsageError("--check-step: 0 or at least 1/1024");
        } else if (a == "--size") o.size = r.integer(a, 16, 4096);
        else if (a == "--frames") o.frames = r.integer(a, 1, 1000);
        else if (a == "--warmup") o.warmup = r.integer(a, 0, 100);
        else if (a == "--error-frames") o.error_frames = r.integer(a, 1, 1000);
        else if (a == "--workers") o.workers = r.integer(a, 1, 8);
        else if (a == "--build-repeats") o.build_repeats = r.integer(a, 1, 100);
        else if (a == "--tf-repeats") o.tf_repeats = r.integer(a, 1, 100);
        else if (a == "--simd") o.simd = hso_tools::parse_simd(a, r.value(a));
        else if (a == "--baseline-render") o.baseline_render = r.value(a);
        else if (a == "--baseline-label") o.baseline_label = r.value(a);
        else if (a == "--render") o.render = r.value(a);
        else if (a == "--baseline-rounds") o.baseline_rounds = r.integer(a, 1, 100);
        else throw UsageError("unknown argument '" + a + "' (see --help)");
    }
    if (o.quick) apply_quick(o, given);
    if (!has(given, "--error-datasets") && !o.quick) o.error_datasets = o.datasets;
    if (!has(given, "--scaling-datasets") && !o.quick) o.scaling_datasets = o.datasets;
    if (!has(given, "--knob-datasets") && !o.quick) o.knob_datasets = o.datasets;
    if (!has(given, "--peer-datasets") && !o.quick) o.peer_datasets = o.datasets;
    if (!has(o.methods, "none")) o.methods.insert(o.methods.begin(), "none");
    return o;
}

}  // namespace hso_bench
