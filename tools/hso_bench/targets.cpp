// Issue 4's targets, the SIMD core's and the older engine's, judged on what this run measured.
// A target whose section did not run shows "not measured"; a miss shows "MISSED" (the report
// must show misses, not hide them).
#include <cmath>

#include "experiments.h"
#include "stats.h"

namespace hso_bench {
namespace {

std::vector<double> scene_values(const Findings &f, double SceneRatios::*field, bool paper_only) {
    std::vector<double> v;
    for (const SceneRatios &s : f.scenes)
        if ((!paper_only || s.in_paper) && std::isfinite(s.*field)) v.push_back(s.*field);
    return v;
}

// How a target's figures read: a ratio ("1.31x"), a share ("12.50%") or a plain number (ns).
enum class Unit { Ratio, Percent, Number };

void add(Table &t, const std::string &target, const std::string &over, const std::vector<double> &values,
         double threshold, bool at_least, Unit unit = Unit::Ratio, bool worst = false) {
    if (values.empty()) {
        t.add({text_cell(target), text_cell(over), text_cell("-"), text_cell("-"), text_cell("-"), text_cell("not measured")});
        return;
    }
    // Most targets are judged on the typical scene (geometric mean); a limit every dataset must
    // keep (memory) on the worst one.
    const double g = worst ? (at_least ? min_of(values) : max_of(values)) : geomean_of(values);
    const bool met = at_least ? g >= threshold : g <= threshold;
    auto cell = [&](double v) {
        return unit == Unit::Percent ? percent_cell(v) : unit == Unit::Number ? number_cell(v, 1) : ratio_cell(v);
    };
    t.add({text_cell(target), text_cell(over), cell(g), cell(min_of(values)), cell(max_of(values)),
           bool_cell(met, "met", "MISSED")});
}

}  // namespace

Section targets_section(const Findings &f) {
    Section s;
    s.title = "Targets";
    s.paragraphs.push_back(
        "Judged on the geometric mean over the scenes (or datasets) listed, the memory limit on the worst "
        "dataset; min and max show the spread. "
        "Speed ratios are time of the other method / time of half-skewed, except for the SIMD target (time at "
        "the scalar level / time at the widest), the older engine's (its time / this build's), VTK's (VTK's time "
        "at step 1 / hso's at the coarsest step reaching VTK's error there) and VolPack's (its render time / hso's "
        "at the step reaching VolPack's error).");
    Table t{"targets", {"target", "over", "measured", "min", "max", "verdict"}};
    add(t, "half-skewed >= 1.31x faster than the octree (template leaps, the paper's)", "paper's datasets, all scenes",
        scene_values(f, &SceneRatios::octree_over_hs_template, true), 1.31, true);
    add(t, "half-skewed >= 1.31x faster than the octree (exact leaps)", "paper's datasets, all scenes",
        scene_values(f, &SceneRatios::octree_over_hs_exact, true), 1.31, true);
    add(t, "half-skewed at least as fast as the distance map (template leaps)", "all scenes",
        scene_values(f, &SceneRatios::dm_over_hs_template, false), 1.0, true);
    add(t, "half-skewed at least as fast as the distance map (exact leaps)", "all scenes",
        scene_values(f, &SceneRatios::dm_over_hs_exact, false), 1.0, true);
    add(t, "distance-map preprocessing >= 70x the half-skewed build (C + H)", "datasets x transfer functions",
        f.dm_over_structure_build, 70.0, true);
    add(t, "H memory <= 12.5% of C, in bytes (worst dataset)", "datasets", f.h_over_c_memory, 0.125, false,
        Unit::Percent, true);
    add(t, "H nodes <= 12.5% of C nodes (worst dataset)", "datasets", f.h_over_c_nodes, 0.125, false, Unit::Percent,
        true);
    add(t, "two workers >= 1.9x one worker (half-skewed render)", "datasets", f.two_over_one_worker, 1.9, true);
    add(t, "half-skewed within 1.5x of the oracle (template leaps)", "all scenes",
        scene_values(f, &SceneRatios::hs_template_over_oracle, false), 1.5, false);
    add(t, "half-skewed within 1.5x of the oracle (exact leaps)", "all scenes",
        scene_values(f, &SceneRatios::hs_exact_over_oracle, false), 1.5, false);
    add(t, "`none` at the widest SIMD level" + (f.widest_level.empty() ? std::string() : " (" + f.widest_level + ")") +
               " >= 5x the scalar level",
        "datasets (translucent, perspective)", f.none_scalar_over_widest, 5.0, true);
    // Issue 25 (against e37bf61): the default renderer 2x, a visible sample at the cost of a dense
    // one, an opaque ray at 100 ns, and a frame that follows the step.
    add(t, "default accelerator >= 2x " + f.baseline_label, "scenes, side by side", f.baseline_over_new, 2.0, true);
    add(t, "translucent <= 6 ns per composited sample per core", "translucent scenes, side by side",
        f.translucent_ns_per_sample, 6.0, false, Unit::Number);
    add(t, "opaque <= 100 ns per ray hit per core", "opaque scenes, side by side", f.opaque_ns_per_ray_hit, 100.0,
        false, Unit::Number);
    add(t, "a translucent frame at step 4 <= 40% of its step-1 time", "translucent scenes, perspective",
        f.step4_over_step1, 0.40, false, Unit::Percent);
    // Issue 10: hso's time to VTK's step-1 error; the ray cast ratio is the one judged (VTK's
    // mapper alone against hso's render), the frame ratio is shown beside it.
    const std::string peer_over = f.peers_note.empty() ? "scenes (datasets x tfs), measured" : "peers " + f.peers_note;
    add(t, "hso reaches VTK fixed-point's step-1 error >= 5x faster (VTK ray cast time; issue 25)", peer_over,
        f.vtk_over_hso_raycast, 5.0, true);
    add(t, "hso reaches VTK fixed-point's step-1 error >= 10x faster (VTK ray cast time)", peer_over,
        f.vtk_over_hso_raycast, 10.0, true);
    add(t, "hso reaches VTK fixed-point's step-1 error >= 10x faster (VTK whole frame)", peer_over,
        f.vtk_over_hso_frame, 10.0, true);
    // Issue 25: at VolPack's error, hso's time on two workers (and, the compass goal, on one)
    // against VolPack's one-thread render.
    const std::string volpack_over =
        f.volpack_note.empty() ? "scenes (datasets x tfs), orthographic, unshaded" : "VolPack " + f.volpack_note;
    add(t, "at VolPack's error, hso on two workers at least as fast as VolPack on one thread", volpack_over,
        f.volpack_over_hso_two, 1.0, true);
    add(t, "at VolPack's error, hso on one worker at least as fast as VolPack on one thread", volpack_over,
        f.volpack_over_hso_one, 1.0, true);
    auto count_row = [&](const std::string &what, uint64_t compared, uint64_t matching) {
        t.add({text_cell(what), text_cell("every comparison"),
               text_cell(std::to_string(matching) + " of " + std::to_string(compared)), text_cell("-"), text_cell("-"),
               compared ? bool_cell(compared == matching, "met", "MISSED") : text_cell("not measured")});
    };
    count_row("images equal " + f.baseline_label + "'s bit for bit", f.baseline_compared, f.baseline_identical);
    count_row("traversal-only passes count exactly what their renders count", f.traversals_checked,
              f.traversals_matching);
    const bool all_identical = f.images_compared == f.images_identical;
    t.add({text_cell("every image equals the unaccelerated one bit for bit"), text_cell("every comparison"),
           text_cell(std::to_string(f.images_identical) + " of " + std::to_string(f.images_compared)), text_cell("-"),
           text_cell("-"), f.images_compared ? bool_cell(all_identical, "met", "MISSED") : text_cell("not measured")});
    s.tables.push_back(t);
    return s;
}

}  // namespace hso_bench
