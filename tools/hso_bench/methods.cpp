#include "methods.h"

#include <memory>

#include "common/core/engine_session.h"
#include "common/core/progress.h"
#include "common/core/tool_error.h"
#include "cpu_pinning.h"
#include "oracle.h"
#include "stats.h"

namespace hso_bench {
namespace {

// The oracle's recording for one engine and scene, in the tool's memory (the engine never
// allocates): the count pass sizes it, the record pass fills it.
struct OracleRecord {
    std::vector<uint64_t> ray_start;
    std::vector<hso::OracleRun> runs;
    hso::OracleRecording view() { return hso::OracleRecording{ray_start.data(), runs.data()}; }
};

std::unique_ptr<OracleRecord> record_oracle(hso_engine *engine, const hso_render_desc &rd, const hso_image &im,
                                            double *ms) {
    const double start = hso_tools::seconds_now();
    auto rec = std::make_unique<OracleRecord>();
    rec->ray_start.resize(size_t(im.width) * im.height + 1);
    hso_tools::check(hso::oracle_count(engine, &rd, &im, rec->ray_start.data()), "oracle count pass");
    rec->runs.resize(rec->ray_start.back());
    hso_tools::check(hso::oracle_record(engine, &rd, &im, rec->view()), "oracle record pass");
    *ms = (hso_tools::seconds_now() - start) * 1e3;
    return rec;
}

}  // namespace

const char *method_name(Method m) {
    switch (m) {
        case Method::None: return "none";
        case Method::OctreeTemplate: return "octree/template";
        case Method::OctreeExact: return "octree/exact";
        case Method::HalfSkewedTemplate: return "half-skewed/template";
        case Method::HalfSkewedExact: return "half-skewed/exact";
        case Method::DistanceMap: return "distance-map";
        default: return "oracle";
    }
}

bool is_octree(Method m) {
    return m == Method::OctreeTemplate || m == Method::OctreeExact || m == Method::HalfSkewedTemplate ||
           m == Method::HalfSkewedExact;
}

bool uses_templates(Method m) { return m == Method::OctreeTemplate || m == Method::HalfSkewedTemplate; }

std::vector<Method> selected_methods(const BenchOptions &o) {
    std::vector<Method> out{Method::None};
    const bool t = has(o.leaps, "template"), e = has(o.leaps, "exact");
    if (has(o.methods, "octree")) {
        if (t) out.push_back(Method::OctreeTemplate);
        if (e) out.push_back(Method::OctreeExact);
    }
    if (has(o.methods, "half-skewed")) {
        if (t) out.push_back(Method::HalfSkewedTemplate);
        if (e) out.push_back(Method::HalfSkewedExact);
    }
    if (has(o.methods, "distance-map")) out.push_back(Method::DistanceMap);
    if (has(o.methods, "oracle")) out.push_back(Method::Oracle);
    return out;
}

hso_render_desc with_method(hso_render_desc rd, Method m) {
    switch (m) {
        case Method::None: rd.accelerator = HSO_ACCEL_NONE; break;
        case Method::OctreeTemplate: rd.accelerator = HSO_ACCEL_OCTREE; rd.leap = HSO_LEAP_TEMPLATE; break;
        case Method::OctreeExact: rd.accelerator = HSO_ACCEL_OCTREE; rd.leap = HSO_LEAP_EXACT; break;
        case Method::HalfSkewedTemplate: rd.accelerator = HSO_ACCEL_HALF_SKEWED; rd.leap = HSO_LEAP_TEMPLATE; break;
        case Method::HalfSkewedExact: rd.accelerator = HSO_ACCEL_HALF_SKEWED; rd.leap = HSO_LEAP_EXACT; break;
        case Method::DistanceMap: rd.accelerator = HSO_ACCEL_DISTANCE_MAP; break;
        case Method::Oracle: rd.accelerator = HSO_ACCEL_NONE; break;  // ignored by the oracle
    }
    return rd;
}

uint64_t structure_bytes(Method m, const hso_memory_requirements &req) {
    const uint64_t templates = uses_templates(m) ? req.template_bytes : 0;
    switch (m) {
        case Method::OctreeTemplate:
        case Method::OctreeExact: return req.octree_bytes + templates;
        case Method::HalfSkewedTemplate:
        case Method::HalfSkewedExact: return req.octree_bytes + req.half_skewed_bytes + templates;
        case Method::DistanceMap: return req.distance_map_bytes;
        default: return 0;
    }
}

std::vector<Measurement> measure(const std::vector<Variant> &variants, const hso_render_desc &scene,
                                 uint32_t size, uint32_t warmup, uint32_t frames) {
    return measure(variants, std::vector<hso_render_desc>(variants.size(), scene), size, warmup, frames);
}

std::vector<Measurement> measure(const std::vector<Variant> &variants, const std::vector<hso_render_desc> &scenes,
                                 uint32_t size, uint32_t warmup, uint32_t frames) {
    if (scenes.size() != variants.size()) throw hso_tools::ToolError("measure: one scene per variant");
    const size_t n = variants.size();
    std::vector<Measurement> out(n);
    std::vector<std::unique_ptr<OracleRecord>> records(n);
    std::vector<hso_image> images(n);
    for (size_t v = 0; v < n; ++v) {
        out[v].image.assign(size_t(size) * size * 4, 0.0f);
        hso_image &im = images[v];
        im = hso_image{};
        im.pixels = out[v].image.data();
        im.width = im.height = size;
        im.format = HSO_FORMAT_RGBA32F;
        if (variants[v].method == Method::Oracle) {
            records[v] = record_oracle(variants[v].engine, scenes[v], im, &out[v].oracle_record_ms);
            out[v].oracle_bytes = records[v]->ray_start.size() * sizeof(uint64_t) +
                                  records[v]->runs.size() * sizeof(hso::OracleRun);
        }
    }
    for (uint32_t round = 0; round < warmup + frames; ++round) {
        for (size_t v = 0; v < n; ++v) {
            const hso_render_desc rd = with_method(scenes[v], variants[v].method);
            const PinnedThread pin(variants[v].cpu);
            hso_render_stats stats{};
            if (variants[v].method == Method::Oracle)
                hso_tools::check(hso::oracle_render(variants[v].engine, &rd, &images[v], records[v]->view(), &stats),
                                 "oracle render");
            else
                hso_tools::check(hso_render(variants[v].engine, &rd, &images[v], &stats),
                                 std::string("render ") + method_name(variants[v].method));
            if (round >= warmup) out[v].ms.push_back(double(stats.nanoseconds) * 1e-6);
            out[v].stats = stats;
        }
    }
    for (Measurement &m : out) {
        m.median_ms = median_of(m.ms);
        m.min_ms = min_of(m.ms);
    }
    return out;
}

}  // namespace hso_bench
