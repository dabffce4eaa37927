// BENCHMARK-ONLY oracle: see oracle.h. Tiles and rays go through the same functions as the
// renderer (prepare_render, make_ray, store_pixel, sum_counters) and replay through the engine's
// kernel, so the only thing the oracle leaves out is deciding where to sample. The traversal
// passes run the renderer's own run sources with the sampling left out instead.
#include "oracle.h"

#include <atomic>
#include <cstring>
#include <limits>

#include "arena/engine.h"
#include "base/pixel.h"
#include "hso_platform/clock.h"
#include "integrate/integrate.h"
#include "kernel/kernel.h"
#include "render/render.h"
#include "setup/camera.h"
#include "setup/ray_bounds.h"
#include "traverse/trace.h"
#include "traverse/traverse_distance_map.h"
#include "traverse/traverse_none.h"
#include "traverse/traverse_octree.h"

namespace hso {
namespace {

enum class Pass { Count, Record, Replay };

struct OracleJob {
    Engine *engine;
    const PreparedRender *prepared;
    TileGrid grid;
    IntegrateRun integrate;        // Replay: the engine's kernel
    uint64_t *counts;              // Count: runs per ray
    const uint64_t *ray_start;     // Record, Replay
    OracleRun *runs_out;           // Record
    const OracleRun *runs_in;      // Replay
    unsigned char *pixels;         // Replay
    std::atomic<bool> mismatch;    // Record: a ray found a different number of runs
};

// Gathers the contributing lattice points of one ray into runs. Writes them only when it has
// somewhere to write, and never more than `capacity`; `n` counts them all regardless.
struct RunSink {
    OracleRun *out = nullptr;
    uint64_t capacity = 0, n = 0;
    Run open{0, 0};

    void add(int64_t k) {
        if (open.end > open.begin && open.end == k) {
            ++open.end;
            return;
        }
        flush();
        open = Run{k, k + 1};
    }
    void flush() {
        if (open.end == open.begin) return;
        if (out && n < capacity) out[n] = open;
        ++n;
        open = Run{0, 0};
    }
};

// The dense walk of HSO_ACCEL_NONE with the scalar reference, noting every point whose sample
// changed the accumulator and the point that terminated the ray. (Every SIMD level composites
// exactly these bits, so one recording serves them all.)
// body(x, y, ray) for every pixel of a tile, with the ray hso_render's scalar path makes for it.
template <class Body>
HSO_INLINE void for_each_ray(const PreparedRender &pr, const PixelRect &rect, Body &&body) {
    for (uint32_t y = rect.y0; y < rect.y1; ++y)
        for (uint32_t x = rect.x0; x < rect.x1; ++x) {
            Ray ray;
            make_ray(pr.camera, pr.space, x, y, pr.setup.step, pr.options.jitter, nullptr, &ray);
            body(x, y, ray);
        }
}

template <class T, bool Shade>
void dense_walk(const RenderSetup &rs, const Ray &ray, WorkerCounters &counters, RunSink &sink) {
    RayAccum acc{};
    for (int64_t k = 0; k < ray.count; ++k) {
        float p[3];
        lattice_position(ray, k, rs.step, p);
        const RayAccum before = acc;
        const bool terminated = integrate_sample<T>(rs, ray, p, acc, counters, Shade);
        if (terminated || std::memcmp(&before, &acc, sizeof acc) != 0) sink.add(k);
        if (terminated) break;
    }
    sink.flush();
}

// A ray's given runs (the record pass's), clipped to its lattice: the replay's run source.
struct GivenRuns {
    const Run *runs;
    uint64_t count;
    int64_t points;
    HSO_INLINE bool next(Run &run, WorkerCounters &) {
        while (count > 0) {
            run = *runs++;
            --count;
            run.begin = run.begin > 0 ? run.begin : 0;
            run.end = run.end < points ? run.end : points;
            if (run.begin < run.end) return true;
        }
        return false;
    }
};

template <class T, bool Shade, Pass P>
void oracle_tile(void *raw, uint32_t tile, uint32_t worker) {
    OracleJob &job = *static_cast<OracleJob *>(raw);
    const PreparedRender &pr = *job.prepared;
    const RenderSetup &rs = pr.setup;
    WorkerCounters &counters = job.engine->scratch(worker)->counters;
    const size_t pixel = pr.float_pixels ? 16 : 4;
    for_each_ray(pr, job.grid.rect(tile), [&](uint32_t x, uint32_t y, const Ray &ray) {
        const size_t r = size_t(y) * job.grid.width + x;
        if (P == Pass::Replay) {
            RayAccum acc{};
            if (ray.count > 0) {
                RayCounters ray_counters(counters);
                ++ray_counters.rays_hit;
                GivenRuns source{job.runs_in + job.ray_start[r], job.ray_start[r + 1] - job.ray_start[r], ray.count};
                trace_ray(rs, ray, source, job.integrate, acc, ray_counters);
                ray_counters.skipped += ray_counters.lattice_points - ray_counters.samples;
            }
            store_pixel(acc.rgba, pr.options.background, pr.float_pixels,
                        job.pixels + size_t(y) * pr.stride + x * pixel);
            return;
        }
        RunSink sink;
        if (P == Pass::Record) {
            sink.out = job.runs_out + job.ray_start[r];
            sink.capacity = job.ray_start[r + 1] - job.ray_start[r];
        }
        if (ray.count > 0) dense_walk<T, Shade>(rs, ray, counters, sink);
        if (P == Pass::Count) job.counts[r] = sink.n;
        if (P == Pass::Record && sink.n != sink.capacity) job.mismatch.store(true, std::memory_order_relaxed);
    });
}

template <class T, bool Shade>
JobFunction pick_pass(Pass p) {
    switch (p) {
        case Pass::Count: return oracle_tile<T, Shade, Pass::Count>;
        case Pass::Record: return oracle_tile<T, Shade, Pass::Record>;
        default: return oracle_tile<T, Shade, Pass::Replay>;
    }
}

template <class T>
JobFunction pick_shading(bool shade, Pass p) {
    return shade ? pick_pass<T, true>(p) : pick_pass<T, false>(p);
}

JobFunction pick_tile(hso_voxel_type type, bool shade, Pass p) {
    switch (type) {
        case HSO_VOXEL_UINT16: return pick_shading<uint16_t>(shade, p);
        case HSO_VOXEL_INT16: return pick_shading<int16_t>(shade, p);
        default: return pick_shading<uint8_t>(shade, p);
    }
}

// The engine's busy flag for one call, as api.cpp holds it for hso_render.
class BusyFlag {
   public:
    explicit BusyFlag(Engine *e) : e_(e) {
        uint32_t expected = 0;
        held_ = e_->busy.compare_exchange_strong(expected, 1, std::memory_order_acquire);
    }
    ~BusyFlag() {
        if (held_) e_->busy.store(0, std::memory_order_release);
    }
    bool held() const { return held_; }

   private:
    Engine *e_;
    bool held_;
};

// The checks and preparation hso_render makes, for any of the oracle's passes: a valid engine,
// its busy flag held for the call, the desc and image resolved (prepare_render). Then body(e, pr)
// runs the pass; stats (may be NULL) get the summed counters and the wall time of the call.
template <class Body>
hso_status prepared_call(hso_engine *handle, const hso_render_desc *desc, const hso_image *image,
                         hso_render_stats *stats, Body &&body) {
    const uint64_t start = platform::clock_ns();
    if (stats) *stats = hso_render_stats{};
    if (!handle) return HSO_ERROR_NULL_POINTER;
    Engine *e = reinterpret_cast<Engine *>(handle);
    if (e->magic != kEngineMagic) return HSO_ERROR_INVALID_ARGUMENT;
    BusyFlag busy(e);
    if (!busy.held()) return HSO_ERROR_BUSY;
    PreparedRender pr;
    RenderPlan plan;
    if (hso_status s = prepare_render(e, desc, image, &pr, &plan); s != HSO_OK) return s;
    // The dense passes record what compositing changes: projections have no oracle.
    if (pr.options.projection != Projection::Composite) return HSO_ERROR_INVALID_ARGUMENT;
    if (hso_status s = body(e, pr, plan); s != HSO_OK) return s;
    if (stats) {
        sum_counters(*e, uint64_t(image->width) * image->height, stats);
        stats->nanoseconds = platform::clock_ns() - start;
    }
    return HSO_OK;
}

// Runs pass P of the oracle over all tiles.
hso_status run_pass(hso_engine *handle, const hso_render_desc *desc, const hso_image *image, Pass pass,
                    OracleJob *job, hso_render_stats *stats) {
    return prepared_call(handle, desc, image, stats, [&](Engine *e, const PreparedRender &pr, const RenderPlan &plan) {
        const uint64_t rays = uint64_t(image->width) * image->height;
        if (pass != Pass::Count && job->ray_start[rays] > 0 && !(pass == Pass::Record ? job->runs_out : job->runs_in))
            return HSO_ERROR_NULL_POINTER;
        job->engine = e;
        job->prepared = &pr;
        job->grid = TileGrid::of(image->width, image->height);
        job->pixels = static_cast<unsigned char *>(image->pixels);
        job->integrate = plan.integrate;
        jobs_run(&e->jobs, pick_tile(e->config.volume.type, pr.options.shade, pass), job, job->grid.count);
        return HSO_OK;
    });
}

// ---- Traversal alone (oracle.h) ----

struct TraversalJob {
    Engine *engine;
    const PreparedRender *prepared;
    TileGrid grid;
    IntegrateRun integrate;   // stops: the engine's kernel
    LaneTile lanes;           // Traverse: the kernel's traversal across rays, if it has one
    unsigned char *pixels;    // Traverse with lanes: they store (unsampled) pixels
    RayStop *stops_out;       // stops
    const RayStop *stops_in;  // Traverse
};

// trace_ray's loop over NoneRuns with the engine's integrator: where it stops the ray, or -1.
int64_t stop_of(const TraversalJob &job, const RenderSetup &rs, const Ray &ray, WorkerCounters &counters) {
    int64_t stop = -1;
    RayAccum acc{};
    NoneRuns source(rs, ray, acc);
    Run run;
    while (source.next(run, counters))
        if (job.integrate(rs, ray, run, acc, counters, &stop)) return stop;
    return -1;
}

// The stops pass: where each ray terminates, and where it would terminate if the smallest
// opacity above 0 terminated it (opacity only grows: that is the first point that raises it).
void stops_tile(void *raw, uint32_t tile, uint32_t worker) {
    TraversalJob &job = *static_cast<TraversalJob *>(raw);
    const PreparedRender &pr = *job.prepared;
    RenderSetup first_opacity = pr.setup;
    first_opacity.termination = std::numeric_limits<float>::denorm_min();
    WorkerCounters &counters = job.engine->scratch(worker)->counters;
    for_each_ray(pr, job.grid.rect(tile), [&](uint32_t x, uint32_t y, const Ray &ray) {
        RayStop s{-1, -1};
        if (ray.count > 0) s = RayStop{stop_of(job, pr.setup, ray, counters), stop_of(job, first_opacity, ray, counters)};
        job.stops_out[size_t(y) * job.grid.width + x] = s;
    });
}

// Whether the ray terminates in `run`: at one of its points, or (pre-integrated) at the point
// just before it, the front of the segment that reaches into the run (segment_span, ray.h). A
// plain ray cannot stop there: that point was skipped, or sampled by the run before.
HSO_INLINE bool stops_in(const RayStop &s, Run run) {
    return s.stop >= 0 && s.stop >= run.begin - 1 && s.stop < run.end;  // -1: never
}

// The stand-ins' integrator, for a ray whose run [begin, end) holds no terminating point: the
// ray's opacity is above 0 once a run has held its first point of opacity (1 stands for any).
HSO_INLINE void pass_run(const RayStop &s, Run run, RayAccum &acc) {
    if (s.first_opacity >= 0 && s.first_opacity < run.end) acc.rgba[3] = 1.0f;
}

// The set-up pass: the rays alone, from the engine's kernel a row of a tile at a time, as renders
// make them. Counting the hit rays and their lattice points keeps the rays alive (and gives a
// check: the same rays_hit as a render).
void setup_tile(void *raw, uint32_t tile, uint32_t worker) {
    TraversalJob &job = *static_cast<TraversalJob *>(raw);
    const PreparedRender &pr = *job.prepared;
    WorkerCounters &counters = job.engine->scratch(worker)->counters;
    const PixelRect rect = job.grid.rect(tile);
    Ray rays[kTileSize];
    for (uint32_t y = rect.y0; y < rect.y1; ++y) {
        job.engine->kernel->rays(pr, rect.x0, rect.x1 - rect.x0, y, rays);  // bounded as renders are
        for (uint32_t x = rect.x0; x < rect.x1; ++x) {
            const Ray &ray = rays[x - rect.x0];
            if (ray.count > 0) {
                ++counters.rays_hit;
                counters.lattice_points += uint64_t(ray.count);
            }
        }
    }
}

// The integrator's stand-in for the kernel's traversal across rays: ends the ray at its
// recorded stop and counts samples as integrate_run does, without sampling.
// The stops reach it through the worker's thread (IntegrateRun has no slot for them: the kernels'
// set-up carries nothing for the benchmark), set by traverse_lanes_tile before the kernel runs.
thread_local const RayStop *t_recorded_stops = nullptr;

bool stop_at_recorded(const RenderSetup &, const Ray &ray, Run run, RayAccum &acc, WorkerCounters &counters,
                      int64_t *stop) {
    const RayStop &s = t_recorded_stops[ray.pixel];
    if (stops_in(s, run)) {
        counters.samples += uint64_t(s.stop + 1 - run.begin);
        *stop = s.stop;
        return true;
    }
    counters.samples += uint64_t(run.end - run.begin);
    pass_run(s, run, acc);
    return false;
}

void traverse_lanes_tile(void *raw, uint32_t tile, uint32_t worker) {
    TraversalJob &job = *static_cast<TraversalJob *>(raw);
    t_recorded_stops = job.stops_in;
    job.lanes(*job.prepared, job.grid.rect(tile), job.pixels, job.engine->tile_rays(worker), stop_at_recorded, nullptr,
              job.engine->scratch(worker)->counters);
}

// trace_ray (trace.h) with the integrator replaced by the recorded stop: the same runs, the
// same counters, no sampling.
template <class Source>
HSO_INLINE void trace_to_stop(const Ray &ray, Source &source, const RayStop &s, RayAccum &acc,
                              WorkerCounters &counters) {
    Run run;
    counters.skipped += uint64_t(ray.first);
    while (source.next(run, counters)) {
        ++counters.runs;
        if (stops_in(s, run)) {
            counters.samples += uint64_t(s.stop + 1 - run.begin);
            ++counters.terminated;
            counters.lattice_points += uint64_t(s.stop + 1);
            return;
        }
        counters.samples += uint64_t(run.end - run.begin);
        pass_run(s, run, acc);
    }
    counters.skipped += uint64_t(ray.count - ray.end);
    counters.lattice_points += uint64_t(ray.count);
}

// The traversal pass: render_rect (render.cpp) with trace_to_stop in place of trace_ray and no
// pixel store.
template <class Source>
void traverse_tile(void *raw, uint32_t tile, uint32_t worker) {
    TraversalJob &job = *static_cast<TraversalJob *>(raw);
    const PreparedRender &pr = *job.prepared;
    const RenderSetup &rs = pr.setup;
    WorkerCounters &totals = job.engine->scratch(worker)->counters;
    const PixelRect rect = job.grid.rect(tile);
    Ray rays[kTileSize];
    for (uint32_t y = rect.y0; y < rect.y1; ++y) {
        job.engine->kernel->rays(pr, rect.x0, rect.x1 - rect.x0, y, rays);  // bounded as renders are
        for (uint32_t x = rect.x0; x < rect.x1; ++x) {
            const Ray &ray = rays[x - rect.x0];
            if (ray.count == 0) continue;
            RayCounters counters(totals);
            ++counters.rays_hit;
            RayAccum acc{};  // composite only (prepared_call): no bound to follow
            Source source(rs, ray, acc);
            trace_to_stop(ray, source, job.stops_in[size_t(y) * job.grid.width + x], acc, counters);
        }
    }
}

// OctreeRuns as hso_render's scalar traversal runs it for the plan's octree and leap rule
// (kernel_scalar.cpp, trace_octree_scalar), constructed as traverse_tile constructs a source.
template <bool Skewed, bool Exact>
struct PlanOctreeRuns : OctreeRuns<Skewed || !Exact> {
    PlanOctreeRuns(const RenderSetup &rs, const Ray &ray, const RayAccum &acc)
        : OctreeRuns<Skewed || !Exact>(rs, ray, acc, Skewed, Exact) {}
};

// The run source hso_render runs for the plan (render.cpp, trace_function; composite only).
JobFunction traversal_for(const RenderPlan &p) {
    switch (p.traversal) {
        case Traversal::None: return traverse_tile<NoneRuns>;
        case Traversal::Octree: return p.exact ? traverse_tile<PlanOctreeRuns<false, true>> : traverse_tile<PlanOctreeRuns<false, false>>;
        case Traversal::DistanceMap: return traverse_tile<DistanceMapRuns>;
        case Traversal::HalfSkewed: return p.exact ? traverse_tile<PlanOctreeRuns<true, true>> : traverse_tile<PlanOctreeRuns<true, false>>;
    }
    return traverse_tile<NoneRuns>;
}

hso_status run_traversal(hso_engine *handle, const hso_render_desc *desc, const hso_image *image,
                         JobFunction fixed, TraversalJob *job, hso_render_stats *stats) {
    return prepared_call(handle, desc, image, stats, [&](Engine *e, const PreparedRender &pr, const RenderPlan &plan) {
        job->engine = e;
        job->prepared = &pr;
        job->grid = TileGrid::of(image->width, image->height);
        job->integrate = plan.integrate;
        job->lanes = plan.lanes;
        job->pixels = static_cast<unsigned char *>(image->pixels);
        JobFunction tile = fixed ? fixed : (job->lanes ? traverse_lanes_tile : traversal_for(plan));
        jobs_run(&e->jobs, tile, job, job->grid.count);
        return HSO_OK;
    });
}

}  // namespace

hso_status oracle_count(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                        uint64_t *ray_start) {
    if (!ray_start) return HSO_ERROR_NULL_POINTER;
    OracleJob job{};
    job.counts = ray_start;
    if (hso_status s = run_pass(engine, desc, image, Pass::Count, &job, nullptr); s != HSO_OK) return s;
    // Counts to offsets: an exclusive prefix sum, with the total after the last ray.
    const uint64_t rays = uint64_t(image->width) * image->height;
    uint64_t total = 0;
    for (uint64_t r = 0; r < rays; ++r) {
        const uint64_t n = ray_start[r];
        ray_start[r] = total;
        total += n;
    }
    ray_start[rays] = total;
    return HSO_OK;
}

hso_status oracle_record(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                         const OracleRecording &recording) {
    if (!recording.ray_start) return HSO_ERROR_NULL_POINTER;  // runs may be NULL when there are none
    OracleJob job{};
    job.ray_start = recording.ray_start;
    job.runs_out = recording.runs;
    if (hso_status s = run_pass(engine, desc, image, Pass::Record, &job, nullptr); s != HSO_OK) return s;
    return job.mismatch.load(std::memory_order_relaxed) ? HSO_ERROR_INVALID_ARGUMENT : HSO_OK;
}

hso_status oracle_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                         const OracleRecording &recording, hso_render_stats *stats) {
    if (stats) *stats = hso_render_stats{};
    if (!recording.ray_start) return HSO_ERROR_NULL_POINTER;  // runs may be NULL when there are none
    OracleJob job{};
    job.ray_start = recording.ray_start;
    job.runs_in = recording.runs;
    return run_pass(engine, desc, image, Pass::Replay, &job, stats);
}

hso_status traversal_stops(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                           RayStop *stops) {
    if (!stops) return HSO_ERROR_NULL_POINTER;
    TraversalJob job{};
    job.stops_out = stops;
    return run_traversal(engine, desc, image, stops_tile, &job, nullptr);
}

hso_status traversal_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                            const RayStop *stops, TraversalPass pass, hso_render_stats *stats) {
    if (stats) *stats = hso_render_stats{};
    if (pass == TraversalPass::Traverse && !stops) return HSO_ERROR_NULL_POINTER;
    TraversalJob job{};
    job.stops_in = stops;
    return run_traversal(engine, desc, image, pass == TraversalPass::SetUp ? setup_tile : nullptr, &job, stats);
}

}  // namespace hso
