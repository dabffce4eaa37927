// Knobs that trade error for time, each measured as a front per scene: time against RMSE versus
// a plain, no-jitter step-1/16 reference. The knobs: the step; the early-termination opacity (at
// step 0.5); jitter (at steps 2 and 1); pre-integrated classification (at steps 4, 2, 1, 0.5). The
// scenes: each knob dataset's translucent and opaque presets (the error section's) and a thin
// shell (transfer_functions/NAME-thin-shell.tf), pre-integration's case.
//
// Timing as the error section's (methods.h measure: in-process frames, variants round-robin),
// with one engine per step: a render at another step than the engine's last rebakes its tables
// (and the pre-integration table, O(n^3)) inside the timed call, so alternating steps on one
// engine would time the rebakes. Each engine keeps its step; the first round's warm-up frames
// absorb the one bake. --knob-rounds rounds, every configuration --error-frames frames per
// round, frame by frame in turn; a configuration's time is the median of its rounds' medians.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "common/core/engine_session.h"
#include "experiments.h"
#include "image_metrics.h"
#include "knob_front.h"
#include "methods.h"
#include "plot.h"
#include "scene.h"
#include "stats.h"

namespace hso_bench {
namespace {

constexpr double kReferenceStep = 1.0 / 16;
constexpr float kDefaultTermination = 0.99f;   // the engine's default (termination_opacity 0)
const std::vector<double> kPlainSteps = {4, 2, 1, 0.5, 0.25};
const std::vector<float> kTerminations = {0.9f, 0.95f, 0.99f, 1.0f};
constexpr double kTerminationStep = 0.5;
const std::vector<double> kJitterSteps = {2, 1};
const std::vector<double> kPreintegrationSteps = {4, 2, 1, 0.5};
const std::vector<std::string> kScenes = {"translucent", "opaque", "thin-shell"};
// Every knob's timings use the default accelerator (hso-render's): octree, exact leaps. All
// accelerators give `none`'s image bit for bit (the error section checks it), so the error
// does not depend on this choice.
constexpr Method kMethod = Method::OctreeExact;

struct Config {
    double step;
    float termination;
    bool jitter, preintegrate;
    bool operator==(const Config &c) const {
        return step == c.step && termination == c.termination && jitter == c.jitter && preintegrate == c.preintegrate;
    }
};

struct Row {
    std::string knob, setting;
    size_t config;
};

struct Result {
    double rmse, ms;
    uint64_t samples;
};

// The configurations of all four fronts, each once, and the rows of the table pointing into them.
struct Plan {
    std::vector<Config> configs;
    std::vector<Row> rows;
    size_t add(const Config &c) {
        for (size_t i = 0; i < configs.size(); ++i)
            if (configs[i] == c) return i;
        configs.push_back(c);
        return configs.size() - 1;
    }
    size_t find(const Config &c) const {
        for (size_t i = 0; i < configs.size(); ++i)
            if (configs[i] == c) return i;
        return configs.size();
    }
};

std::string text_of(double v) { return general_cell(v).text; }

Plan knob_plan() {
    Plan p;
    for (double s : kPlainSteps) p.rows.push_back({"step", text_of(s), p.add({s, kDefaultTermination, false, false})});
    for (float t : kTerminations) {
        std::string setting = text_of(double(t)) + (t == kDefaultTermination ? " (default)" : t == 1.0f ? " (off)" : "");
        p.rows.push_back({"termination, step " + text_of(kTerminationStep), setting,
                          p.add({kTerminationStep, t, false, false})});
    }
    for (double s : kJitterSteps)
        for (bool j : {true, false})
            p.rows.push_back({"jitter, step " + text_of(s), j ? "on" : "off", p.add({s, kDefaultTermination, j, false})});
    for (double s : kPreintegrationSteps)
        p.rows.push_back({"pre-integration", "step " + text_of(s), p.add({s, kDefaultTermination, false, true})});
    return p;
}

hso_render_desc config_desc(const hso_tools::VolumeFile &v, const std::string &kind, const Config &c) {
    hso_render_desc rd = scene_desc(v, false, shade_for(kind), c.step);
    rd.termination_opacity = c.termination;
    rd.jitter = c.jitter ? 1 : 0;
    rd.preintegrate = c.preintegrate ? 1 : 0;
    return rd;
}

// The thin shell's two derived lines, and its row of the summary table.
struct ShellVerdict {
    std::vector<std::string> lines;
    double rmse_ratio, match_step, match_ms, pre_ms;
    StepMatch::Kind kind;
};

ShellVerdict thin_shell_verdict(const Plan &plan, const std::vector<Result> &r) {
    const Result &pre = r[plan.find({2, kDefaultTermination, false, true})];
    const Result &plain = r[plan.find({2, kDefaultTermination, false, false})];
    std::vector<FrontPoint> front;
    for (double s : kPlainSteps) {
        const Result &x = r[plan.find({s, kDefaultTermination, false, false})];
        front.push_back({s, x.rmse, x.ms});
    }
    const StepMatch m = plain_step_reaching(front, pre.rmse);
    ShellVerdict v{{}, pre.rmse / plain.rmse, m.step, m.ms, pre.ms, m.kind};
    v.lines.push_back("(a) Pre-integration at step 2 / plain at step 2, RMSE: " + number_cell(pre.rmse, 6).text + " / " +
                      number_cell(plain.rmse, 6).text + " = " + number_cell(v.rmse_ratio, 2).text + ".");
    std::string b = "(b) Plain classification at pre-integration's step-2 RMSE (" + number_cell(pre.rmse, 6).text + "): ";
    switch (m.kind) {
        case StepMatch::Interpolated:
            b += "step " + number_cell(m.step, 3).text + " (log-linear between the measured steps), about " +
                 number_cell(m.ms, 1).text + " ms, against pre-integration's " + number_cell(pre.ms, 1).text +
                 " ms at step 2: plain / pre-integrated time " + ratio_cell(m.ms / pre.ms).text + ".";
            break;
        case StepMatch::AtCoarsest:
            b += "already reached at plain step " + text_of(m.step) + " (" + number_cell(m.ms, 1).text +
                 " ms, against pre-integration's " + number_cell(pre.ms, 1).text + " ms): no gain from pre-integration.";
            break;
        case StepMatch::BeyondFinest:
            b += "not reached at the finest plain step measured (" + text_of(m.step) + ", " + number_cell(m.ms, 1).text +
                 " ms); the plain time at equal error is more than that, against pre-integration's " +
                 number_cell(pre.ms, 1).text + " ms (ratio more than " + ratio_cell(m.ms / pre.ms).text + ").";
            break;
        case StepMatch::NoData: b += "no usable plain point."; break;
    }
    v.lines.push_back(b);
    return v;
}

}  // namespace

void run_knobs(const BenchOptions &o, DatasetCache &data, Report &report) {
    const Plan plan = knob_plan();
    Section sec;
    sec.title = "Knobs: time against error";
    sec.paragraphs.push_back(
        "Each knob as a front: RMSE (over the four premultiplied RGBA32F channels) against a plain, no-jitter render at "
        "step 1/16 of the same scene (perspective, " + std::to_string(o.size) + "x" + std::to_string(o.size) +
        ", termination at the default 0.99), and the render time. Knobs: the step (plain, no jitter); the early "
        "ray termination opacity at step 0.5 (1 = off; note the reference itself terminates at 0.99); jitter at steps 2 "
        "and 1 (against the same no-jitter reference, so jitter's error includes its noise); pre-integrated "
        "classification at steps 4, 2, 1, 0.5 (no jitter). Scenes: the translucent and opaque presets of the error section "
        "and a thin shell (`NAME-thin-shell.tf`: opaque-ish over a band 4 values wide, its value chosen per dataset from "
        "the histogram; each file says why). All renders use the default accelerator (octree, exact leaps), which gives "
        "the unaccelerated image bit for bit. Time: in-process renders, one engine per step (so no table is rebaked "
        "inside a timed call); " + std::to_string(o.knob_rounds) + " rounds, in each every configuration renders " +
        std::to_string(o.error_frames) + " frames in turn (one warm-up round first), and a time is the median of its "
        "rounds' medians; `vs step 1` is that time over plain step 1's. `samples` are the last frame's (deterministic). "
        "Rows that name the same configuration (termination 0.99 = step 0.5, jitter off = that step) are one measurement.");
    Table summary{"knobs_thin_shell", {"dataset", "pre step 2 RMSE / plain step 2", "plain step at that RMSE", "its ms",
                                       "pre step 2 ms", "plain / pre time"}};
    uint32_t shell_scenes = 0, shell_wins = 0;
    // hso-render's default (plain, step 0.5, no jitter, termination 0.99) against every measured
    // configuration that reaches its error: which is the fastest there.
    Table fastest{"knobs_fastest", {"dataset", "scene", "default RMSE (plain, step 0.5)", "default ms",
                                    "fastest at that RMSE or below", "its RMSE", "its ms", "default / fastest time"}};
    uint32_t default_scenes = 0, default_fastest = 0;
    for (const std::string &name : o.knob_datasets) {
        const BenchDataset &bd = *find_bench_dataset(name);
        const hso_tools::VolumeFile &v = data.get(name);
        // One engine per step (the pre-integration table is kept in each).
        std::map<double, std::unique_ptr<hso_tools::EngineSession>> engines;
        for (const Config &c : plan.configs)
            if (!engines.count(c.step))
                engines[c.step] = std::make_unique<hso_tools::EngineSession>(v, o.workers, 0, false, o.simd, true);
        for (const std::string &kind : kScenes) {
            std::fprintf(stderr, "knobs: %s %s\n", name.c_str(), kind.c_str());
            const hso_tools::TransferTable tf = load_table(transfer_function_path(o.tf_dir, bd, kind));
            const hso_transfer_function_desc tfd = tf.desc();
            for (auto &e : engines)
                hso_tools::check(hso_engine_set_transfer_function(e.second->get(), &tfd), "transfer function");
            hso_engine *any = engines.begin()->second->get();
            const Config reference_config{kReferenceStep, kDefaultTermination, false, false};
            const std::vector<Measurement> ref = measure({Variant{any, kMethod}}, {config_desc(v, kind, reference_config)},
                                                         o.size, 0, 1);
            std::vector<Variant> variants;
            std::vector<hso_render_desc> descs;
            for (const Config &c : plan.configs) {
                variants.push_back(Variant{engines[c.step]->get(), kMethod});
                descs.push_back(config_desc(v, kind, c));
            }
            std::vector<std::vector<double>> round_ms(plan.configs.size());
            std::vector<Measurement> last;
            for (uint32_t round = 0; round < o.knob_rounds; ++round) {
                last = measure(variants, descs, o.size, round == 0 ? std::max(1u, o.warmup) : 0, o.error_frames);
                for (size_t i = 0; i < last.size(); ++i) round_ms[i].push_back(last[i].median_ms);
            }
            std::vector<Result> results;
            for (size_t i = 0; i < plan.configs.size(); ++i)
                results.push_back(Result{image_error(last[i].image, ref[0].image).rmse, median_of(round_ms[i]),
                                         last[i].stats.samples});
            const double step1_ms = results[plan.find({1, kDefaultTermination, false, false})].ms;

            Table table{"knobs_" + name + "_" + kind, {"knob", "setting", "RMSE", "render ms", "samples", "vs step 1"}};
            table.caption = "**" + name + ", " + kind + "** (reference: plain step 1/16, " +
                            number_cell(ref[0].median_ms, 0).text + " ms)";
            std::map<std::string, Series> series;
            std::vector<std::string> order;
            for (const Row &row : plan.rows) {
                const Result &r = results[row.config];
                table.add({text_cell(row.knob), text_cell(row.setting), number_cell(r.rmse, 6), number_cell(r.ms, 1),
                           count_cell(r.samples), ratio_cell(r.ms / step1_ms)});
                // Plot: one polyline per knob; jitter's "off" points are the step front's.
                const std::string line = row.knob.rfind("jitter", 0) == 0 ? (row.setting == "on" ? "jitter on" : "")
                                         : row.knob.rfind("termination", 0) == 0 ? "termination, step 0.5"
                                                                                  : row.knob;
                if (line.empty()) continue;
                if (!series.count(line)) order.push_back(line);
                Series &s = series[line];
                s.name = line;
                s.x.push_back(r.rmse);
                s.y.push_back(r.ms);
                s.labels.push_back(row.knob == "step" || row.knob == "pre-integration" ? row.setting
                                   : line == "jitter on"                                ? row.knob.substr(8)
                                                                                        : row.setting.substr(0, row.setting.find(' ')));
            }
            {
                const size_t d = plan.find({0.5, kDefaultTermination, false, false});
                size_t best = d;
                for (size_t i = 0; i < results.size(); ++i)
                    if (results[i].rmse <= results[d].rmse && results[i].ms < results[best].ms) best = i;
                std::string what;
                for (const Row &row : plan.rows)
                    if (row.config == best && what.empty()) what = row.knob + " " + row.setting;
                const Config &c = plan.configs[best];
                if (c.preintegrate) what = "pre-integration, step " + text_of(c.step);
                else if (best == d) what = "the default";
                ++default_scenes;
                default_fastest += best == d;
                fastest.add({text_cell(name), text_cell(kind), number_cell(results[d].rmse, 6), number_cell(results[d].ms, 1),
                             text_cell(what), number_cell(results[best].rmse, 6), number_cell(results[best].ms, 1),
                             ratio_cell(results[d].ms / results[best].ms)});
            }
            if (kind == "thin-shell") {
                const ShellVerdict verdict = thin_shell_verdict(plan, results);
                table.notes = verdict.lines;
                ++shell_scenes;
                // A win only where the table shows it: plain at equal error slower than pre-integration.
                const bool win = (verdict.kind == StepMatch::Interpolated || verdict.kind == StepMatch::BeyondFinest) &&
                                 verdict.match_ms > verdict.pre_ms;
                shell_wins += win;
                summary.add({text_cell(name), number_cell(verdict.rmse_ratio, 2),
                             verdict.kind == StepMatch::Interpolated ? number_cell(verdict.match_step, 3)
                             : verdict.kind == StepMatch::BeyondFinest ? text_cell("< " + text_of(verdict.match_step))
                             : verdict.kind == StepMatch::AtCoarsest   ? text_cell(">= " + text_of(verdict.match_step))
                                                                       : text_cell("-"),
                             verdict.kind == StepMatch::BeyondFinest ? text_cell("> " + number_cell(verdict.match_ms, 1).text)
                                                                     : number_cell(verdict.match_ms, 1),
                             number_cell(verdict.pre_ms, 1),
                             verdict.kind == StepMatch::BeyondFinest ? text_cell("> " + ratio_cell(verdict.match_ms / verdict.pre_ms).text)
                                                                     : ratio_cell(verdict.match_ms / verdict.pre_ms)});
            }
            sec.tables.push_back(table);
            if (!o.out_dir.empty()) {
                const std::string file = "knobs_" + name + "_" + kind + ".png";
                PlotSpec spec;
                spec.title = name + " (" + kind + "): knobs, render time against error";
                spec.x_label = "RMSE against plain step 1/16 (RGBA32F)";
                spec.y_label = "median render ms";
                std::vector<Series> lines;
                for (const std::string &l : order) lines.push_back(series[l]);
                const std::string problem = write_plot(o.out_dir + "/" + file, spec, lines);
                if (!problem.empty()) std::fprintf(stderr, "hso-bench: plot %s\n", problem.c_str());
                sec.plots.push_back(Plot{file, name + " " + kind + ": knobs, time against RMSE"});
            }
        }
    }
    if (default_scenes) {
        sec.paragraphs.push_back(
            "Fastest at the default's error (`knobs_fastest`): for each scene, among every configuration measured above, "
            "the fastest whose RMSE is at most that of hso-render's default (plain classification, step 0.5, no jitter, "
            "termination 0.99). The default was itself the fastest in " + std::to_string(default_fastest) + " of " +
            std::to_string(default_scenes) + " scenes.");
        sec.tables.push_back(fastest);
    }
    if (shell_scenes) {
        sec.paragraphs.push_back(
            "Thin shell summary (the last table): pre-integration at step 2 against plain classification at the same "
            "error, the plain step found by log-linear interpolation of RMSE and time between the measured plain steps "
            "(no extrapolation: `<` means not reached at step 0.25). Pre-integration at step 2 is faster than plain at "
            "equal error (shown by the table: interpolated, or not reached by plain step 0.25 whose time is already above "
            "pre-integration's) in " + std::to_string(shell_wins) + " of " + std::to_string(shell_scenes) + " thin-shell scenes.");
        sec.tables.push_back(summary);
    }
    report.sections.push_back(sec);
}

}  // namespace hso_bench
