// One hso-render process for one scene: run it with --json and read what the baseline section
// needs from its report (the median of the hso_render calls alone, the SIMD level, the counters).
#pragma once

#include <string>
#include <vector>

namespace hso_bench {

struct RenderProcess {
    double render_median_ms;   // timings_ms.render_median
    std::string simd;          // settings.simd; "" for a build from before the SIMD core
    double rays_hit, samples, runs, node_visits;   // stats (0 where the report has none)
};

// Runs `binary args...` (args must include --json). Throws ToolError with the process's
// standard error if it fails or prints no render_median.
RenderProcess run_render_process(const std::string &binary, const std::vector<std::string> &args);

}  // namespace hso_bench
