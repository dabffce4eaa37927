// Timing traversals alone (the oracle library's traversal passes, engine/oracle/oracle.h): per
// variant a set-up pass (make_ray only) and a traversal pass (make_ray and the accelerator's
// runs up to where a real render terminated each ray, no sampling), round-robin like measure().
#pragma once

#include <cstdint>
#include <vector>

#include "hso/hso.h"
#include "methods.h"

namespace hso_bench {

struct TraversalMeasurement {
    double setup_ms = 0, traverse_ms = 0;   // medians over the timed rounds (wall time of the call)
    hso_render_stats stats{};               // of the last traversal pass (deterministic)
};

// Every variant's set-up and traversal passes, warmup + frames rounds, at size x size. The
// per-ray stops come from one real render per engine. The oracle method is refused. Throws
// ToolError.
std::vector<TraversalMeasurement> measure_traversal(const std::vector<Variant> &variants, const hso_render_desc &scene,
                                                    uint32_t size, uint32_t warmup, uint32_t frames);

// True if two renders' counters agree in every field but the clock.
bool same_counters(const hso_render_stats &a, const hso_render_stats &b);

}  // namespace hso_bench
