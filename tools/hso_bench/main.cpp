// hso-bench: the paper's experiment, the SIMD levels, an older engine side by side, speed
// against error, the analytic case, scaling and cost growth, with the oracle as the floor. See
// options.cpp for the command line and docs/BENCHMARKS.md for what a full run shows.
#include <cstdio>
#include <filesystem>

#include "common/core/engine_session.h"
#include "common/core/progress.h"
#include "common/core/tool_error.h"
#include "cpu_pinning.h"
#include "experiments.h"
#include "histogram.h"
#include "machine.h"
#include "options.h"
#include "simd_support.h"
#include "volpack_driver.h"
#include "vtk_driver.h"

using namespace hso_bench;

namespace {

std::string join(const std::vector<std::string> &v) {
    std::string s;
    for (const std::string &x : v) s += (s.empty() ? "" : ",") + x;
    return s;
}

std::string settings_text(const BenchOptions &o, const SimdSupport &simd) {
    std::string steps;
    for (double s : o.steps) steps += (steps.empty() ? "" : ",") + general_cell(s).text;
    return std::string(o.quick ? "--quick; " : "") + "sections " + join(o.sections) + "; datasets " + join(o.datasets) +
           "; methods " + join(o.methods) + "; leaps " + join(o.leaps) + "; " + std::to_string(o.size) + "x" +
           std::to_string(o.size) + ", step " + general_cell(o.step).text + ", " + std::to_string(o.frames) +
           " frames after " + std::to_string(o.warmup) + " warm-up (" + std::to_string(o.error_frames) + " per error step), " + std::to_string(o.workers) +
           " workers; SIMD " + hso_tools::simd_name(o.simd) +
           (o.simd == HSO_SIMD_AUTO ? std::string(" = ") + hso_tools::simd_name(simd.automatic) : std::string()) +
           " (the levels section runs every level); error steps " + steps +
           (has(o.sections, "baseline") && !o.baseline_render.empty()
                ? "; baseline " + o.baseline_label + " (" + o.baseline_render + "), " + std::to_string(o.baseline_rounds) +
                      " rounds"
                : std::string()) +
           (has(o.sections, "peers")
                ? "; peers " + join(o.peers) + " (" + join(o.peer_mappers) + ") on " + join(o.peer_datasets) +
                      ", reference step " + general_cell(o.peer_reference_step).text + ", " +
                      std::to_string(o.peer_rounds) + " rounds"
                : std::string()) +
           (has(o.sections, "knobs")
                ? "; knobs on " + join(o.knob_datasets) + ", " + std::to_string(o.knob_rounds) + " rounds"
                : std::string()) +
           "; build type " + HSO_BENCH_BUILD_TYPE + ", compiler " + __VERSION__;
}

// The PNG directory as seen from the document that will include the markdown.
std::string plot_prefix_for(const std::string &doc, const std::string &out_dir) {
    if (out_dir.empty()) return "";
    namespace fs = std::filesystem;
    const fs::path doc_dir = fs::absolute(doc).parent_path();
    const fs::path rel = fs::absolute(out_dir).lexically_relative(doc_dir);
    return rel.empty() ? "" : rel.generic_string() + "/";
}

int run(int argc, char **argv) {
    const BenchOptions o = parse_options(argc, argv);
    DatasetCache data(o.data_dir);
    if (o.histogram) {
        for (const std::string &name : o.datasets) std::printf("%s\n", histogram_summary(data.get(name)).c_str());
        return 0;
    }
    if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
    if (!o.doc_path.empty() && !std::filesystem::exists(o.doc_path))
        throw hso_tools::UsageError("--doc " + o.doc_path + ": no such file");

    const SimdSupport simd = simd_support();
    bool simd_available = o.simd == HSO_SIMD_AUTO;
    for (hso_simd l : simd.levels) simd_available = simd_available || l == o.simd;
    if (!simd_available)
        throw hso_tools::UsageError(std::string("--simd ") + hso_tools::simd_name(o.simd) +
                                    ": this CPU (or build) lacks it; it has " + simd_support_text(simd));
    // Asked for by name, a missing peer is an error before any work; in a default run the peers
    // section only notes it (run_peers).
    if (o.peers_asked && has(o.sections, "peers")) {
        for (const std::string &peer : o.peers) {
            const std::string missing = peer == "vtk" ? vtk_unavailable_reason()
                                                      : volpack_unavailable_reason(volpack_driver_beside_me());
            if (!missing.empty()) throw hso_tools::ToolError("--peers " + peer + ": " + missing);
        }
    }
    const MachineInfo machine = machine_info();
    Report report;
    report.command = o.command_line;
    report.cpu = machine.cpu;
    report.simd = simd_support_text(simd);
    report.date = machine.date;
    report.commit = machine.commit;
    report.settings = settings_text(o, simd);
    const std::string load_at_start = load_average();
    const std::string cpus_at_start = cpu_speeds_text(calibrate_cpus());
    Findings findings;
    findings.baseline_label = o.baseline_label;
    const double start = hso_tools::seconds_now();
    std::string section_times;
    auto timed = [&](const char *section, auto &&run_section) {
        if (!has(o.sections, section)) return;
        const double t0 = hso_tools::seconds_now();
        run_section();
        const double s = hso_tools::seconds_now() - t0;
        std::fprintf(stderr, "%s: %.0f s\n", section, s);
        section_times += std::string(section_times.empty() ? "" : ", ") + section + " " + number_cell(s, 0).text + " s";
    };
    timed("frames", [&] { run_frames(o, data, report); });
    timed("paper", [&] { run_paper_experiment(o, data, report, findings); });
    timed("levels", [&] { run_levels(o, data, report, findings); });
    timed("baseline", [&] { run_baseline(o, data, report, findings); });
    timed("error", [&] { run_speed_error(o, data, report, findings); });
    timed("knobs", [&] { run_knobs(o, data, report); });
    timed("peers", [&] { run_peers(o, data, report, findings); });
    timed("analytic", [&] { run_analytic(o, report, findings); });
    timed("scaling", [&] { run_scaling(o, data, report, findings); });
    timed("growth", [&] { run_growth(o, data, report, findings); });
    const double seconds = hso_tools::seconds_now() - start;
    report.settings += "; ran in " + number_cell(seconds, 0).text + " s (" + section_times + ")";
    report.load = load_at_start + " / " + load_average();
    report.cpu_speeds = cpus_at_start + " / " + cpu_speeds_text(calibrate_cpus());
    // The user's table first (frames, when it ran), then the targets, then the sections.
    const bool frames_ran = has(o.sections, "frames");
    report.sections.insert(report.sections.begin() + (frames_ran ? 1 : 0), targets_section(findings));

    if (!o.out_dir.empty()) report.write(o.out_dir);
    if (!o.doc_path.empty()) splice_into_document(o.doc_path, report.markdown(plot_prefix_for(o.doc_path, o.out_dir)));
    if (o.out_dir.empty()) {
        std::fputs(report.markdown("").c_str(), stdout);
    } else {
        // The frame times and the verdicts on the terminal; everything else is in the files.
        Report summary = report;
        summary.sections.resize(frames_ran ? 2 : 1);
        std::fputs(summary.markdown("").c_str(), stdout);
        std::printf("wrote %s/bench.md, bench.json, *.csv and plots (%.0f s)\n", o.out_dir.c_str(), seconds);
    }
    return findings.all_exact() ? 0 : 3;
}

}  // namespace

int main(int argc, char **argv) { return hso_tools::run_tool("hso-bench", run, argc, argv); }
