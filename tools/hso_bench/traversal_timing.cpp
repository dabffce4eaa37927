#include "traversal_timing.h"

#include <map>

#include "common/core/engine_session.h"
#include "common/core/tool_error.h"
#include "oracle.h"
#include "stats.h"

namespace hso_bench {

bool same_counters(const hso_render_stats &a, const hso_render_stats &b) {
    return a.rays == b.rays && a.rays_hit == b.rays_hit && a.lattice_points == b.lattice_points &&
           a.samples == b.samples && a.node_visits == b.node_visits && a.level_shifts_down == b.level_shifts_down &&
           a.level_shifts_up == b.level_shifts_up && a.leaps == b.leaps && a.skipped == b.skipped &&
           a.runs == b.runs && a.terminated == b.terminated;
}

std::vector<TraversalMeasurement> measure_traversal(const std::vector<Variant> &variants, const hso_render_desc &scene,
                                                    uint32_t size, uint32_t warmup, uint32_t frames) {
    // The passes write no pixels, but they check the image like hso_render does.
    std::vector<float> pixels(size_t(size) * size * 4, 0.0f);
    hso_image im{};
    im.pixels = pixels.data();
    im.width = im.height = size;
    im.format = HSO_FORMAT_RGBA32F;
    // The stops depend on the engine (its transfer function) and the scene, not on the method.
    std::map<hso_engine *, std::vector<hso::RayStop>> stops;
    for (const Variant &v : variants) {
        if (v.method == Method::Oracle) throw hso_tools::ToolError("the oracle has no traversal to time");
        std::vector<hso::RayStop> &s = stops[v.engine];
        if (!s.empty()) continue;
        s.resize(size_t(size) * size);
        hso_tools::check(hso::traversal_stops(v.engine, &scene, &im, s.data()), "traversal stops");
    }
    const size_t n = variants.size();
    std::vector<TraversalMeasurement> out(n);
    std::vector<std::vector<double>> setup(n), traverse(n);
    for (uint32_t round = 0; round < warmup + frames; ++round)
        for (size_t i = 0; i < n; ++i) {
            const hso_render_desc rd = with_method(scene, variants[i].method);
            const hso::RayStop *s = stops[variants[i].engine].data();
            hso_render_stats st{};
            hso_tools::check(hso::traversal_render(variants[i].engine, &rd, &im, nullptr, hso::TraversalPass::SetUp, &st),
                             "set-up pass");
            if (round >= warmup) setup[i].push_back(double(st.nanoseconds) * 1e-6);
            hso_tools::check(hso::traversal_render(variants[i].engine, &rd, &im, s, hso::TraversalPass::Traverse, &st),
                             std::string("traversal pass ") + method_name(variants[i].method));
            if (round >= warmup) traverse[i].push_back(double(st.nanoseconds) * 1e-6);
            out[i].stats = st;
        }
    for (size_t i = 0; i < n; ++i) {
        out[i].setup_ms = median_of(setup[i]);
        out[i].traverse_ms = median_of(traverse[i]);
    }
    return out;
}

}  // namespace hso_bench
