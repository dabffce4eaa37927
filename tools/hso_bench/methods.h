// The methods hso-bench compares (an accelerator with a leap mode, or the oracle) and the one
// way every timing is taken: all variants of a scene rendered round-robin, warm-up rounds first,
// so a burst of load from elsewhere on the machine hits every method alike.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"
#include "options.h"

namespace hso_bench {

enum class Method { None, OctreeTemplate, OctreeExact, HalfSkewedTemplate, HalfSkewedExact, DistanceMap, Oracle };

const char *method_name(Method m);      // "none", "octree/template", ..., "oracle"
bool is_octree(Method m);               // octree or half-skewed, either leap
bool uses_templates(Method m);

// The methods --methods and --leaps select, in report order (none first).
std::vector<Method> selected_methods(const BenchOptions &o);

// The desc with the method's accelerator and leap mode (the oracle ignores both).
hso_render_desc with_method(hso_render_desc rd, Method m);

// Bytes of the structure a method reads (from hso_memory_requirements): C (+ templates),
// C + H (+ templates), the distance map; the oracle's recording is reported separately.
uint64_t structure_bytes(Method m, const hso_memory_requirements &req);

struct Variant {
    hso_engine *engine;
    Method method;
    int cpu = -1;   // a one-worker engine's renders pinned to this CPU (cpu_pinning.h); -1: not pinned
};

struct Measurement {
    std::vector<double> ms;       // the timed frames (hso_render_stats::nanoseconds)
    double median_ms = 0, min_ms = 0;
    hso_render_stats stats{};     // of the last frame (deterministic)
    std::vector<float> image;     // RGBA32F, the last frame
    uint64_t oracle_bytes = 0;    // the oracle's recording
    double oracle_record_ms = 0;  // its count and record passes
};

// Renders every variant warmup + frames times at size x size, round-robin. Throws ToolError.
std::vector<Measurement> measure(const std::vector<Variant> &variants, const hso_render_desc &scene,
                                 uint32_t size, uint32_t warmup, uint32_t frames);
// The same with a scene per variant (scenes[v] for variants[v], e.g. other steps or knobs).
std::vector<Measurement> measure(const std::vector<Variant> &variants, const std::vector<hso_render_desc> &scenes,
                                 uint32_t size, uint32_t warmup, uint32_t frames);

}  // namespace hso_bench
