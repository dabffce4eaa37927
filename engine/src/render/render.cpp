// Rendering: see render.h. prepare_render() resolves the options, takes the render plan
// (render_plan.h: the traversal and the kernel's functions) and sets up what the kernels read;
// then every tile of the image runs through the plan on the job system.
#include "render/ray_bounds_build.h"
#include "render/render.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/byte_spans.h"
#include "base/defaults.h"
#include "base/pixel.h"
#include "build/distance_map.h"
#include "build/segment_table.h"
#include "build/transfer_function.h"
#include "hso_platform/clock.h"
#include "octree/leap.h"
#include "render/extreme_setup.h"
#include "setup/camera.h"
#include "traverse/trace.h"
#include "traverse/traverse_distance_map.h"
#include "traverse/traverse_none.h"

namespace hso {
namespace {

hso_status resolve_options(const Engine &e, const hso_render_desc &d, RenderOptions *o) {
    o->step = d.step == 0.0f ? kDefaultStep : d.step;
    if (!(o->step >= 1.0f / 1024.0f && o->step <= 64.0f)) return HSO_ERROR_INVALID_ARGUMENT;
    o->termination = d.termination_opacity == 0.0f ? kDefaultTermination : d.termination_opacity;
    if (!(o->termination > 0.0f && o->termination <= 1.0f)) return HSO_ERROR_INVALID_ARGUMENT;
    for (int i = 0; i < 4; ++i) {
        if (!(d.background[i] >= 0.0f && d.background[i] <= 1.0f)) return HSO_ERROR_INVALID_ARGUMENT;
        o->background[i] = d.background[i];
    }
    const uint32_t shading = enum_bits(d.shading), accel = enum_bits(d.accelerator),
                   leap = enum_bits(d.leap), resume = enum_bits(d.resume);
    if (shading > HSO_SHADING_PHONG || accel > HSO_ACCEL_DISTANCE_MAP || leap > HSO_LEAP_EXACT ||
        resume > HSO_RESUME_HIGHEST)
        return HSO_ERROR_INVALID_ENUM;
    o->shade = shading == HSO_SHADING_PHONG;
    // Defaults are the fastest exact choices measured (docs/DESIGN.md, "Choosing the defaults").
    o->accel = accel == HSO_ACCEL_DEFAULT ? HSO_ACCEL_OCTREE : hso_accelerator(accel);
    o->accel_default = accel == HSO_ACCEL_DEFAULT;
    o->exact = leap != HSO_LEAP_TEMPLATE;
    o->resume = resume == HSO_RESUME_DEFAULT ? HSO_RESUME_HIGHEST : hso_resume(resume);
    if (d.jitter > 1) return HSO_ERROR_INVALID_ARGUMENT;
    o->jitter = d.jitter == 1;
    if (o->accel == HSO_ACCEL_DISTANCE_MAP && !e.config.distance_map) return HSO_ERROR_NOT_BUILT;
    if (d.preintegrate > 1) return HSO_ERROR_INVALID_ARGUMENT;
    o->preintegrate = d.preintegrate == 1;
    if (o->preintegrate && !e.config.preintegration) return HSO_ERROR_NOT_BUILT;
    const uint32_t mode = enum_bits(d.mode);
    if (mode > HSO_MODE_MINIP) return HSO_ERROR_INVALID_ENUM;
    o->projection = mode == HSO_MODE_MIP     ? Projection::Maximum
                    : mode == HSO_MODE_MINIP ? Projection::Minimum
                                             : Projection::Composite;
    if (o->projection != Projection::Composite && (o->shade || o->preintegrate)) return HSO_ERROR_INVALID_ARGUMENT;
    // Labels have no order to project and no blend to pre-integrate (hso.h LABEL MAPS).
    o->labels = e.tf.set && e.tf.labels;
    if (o->labels && (o->projection != Projection::Composite || o->preintegrate)) return HSO_ERROR_INVALID_ARGUMENT;
    // A brick's segments and extremes would span bricks (hso.h, BRICKS).
    if (e.config.volume.brick && (o->projection != Projection::Composite || o->preintegrate))
        return HSO_ERROR_INVALID_ARGUMENT;
    // The leaves' levels say where compositing's octants of C are transparent, plain or
    // pre-integrated (leaf_levels.h); everywhere else the highest octant is found level by level,
    // as one level up does.
    if (o->resume == HSO_RESUME_HIGHEST &&
        (o->accel != HSO_ACCEL_OCTREE || !o->exact || o->projection != Projection::Composite))
        o->resume = HSO_RESUME_UP_ONE;
    return HSO_OK;
}

// The plan's traversal of one ray into acc, for the scalar tile loop (render_rect): the
// scalar traversals' own entries (trace_octree_scalar's signature; only the octree reads its
// choices), or nullptr for HSO_ACCEL_NONE, the whole lattice one run, which render_rect<true>
// runs inline (the usual path of projections at every level: no call per ray).
using TraceRay = void (*)(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                          WorkerCounters &counters, bool skewed, bool exact);

void trace_distance_map(const RenderSetup &rs, const Ray &ray, RayAccum &acc, IntegrateRun integrate,
                        WorkerCounters &counters, bool, bool) {
    trace_distance_map_scalar(rs, ray, acc, integrate, counters);
}

TraceRay trace_function(Traversal t) {
    switch (t) {
        case Traversal::None: return nullptr;
        case Traversal::DistanceMap: return trace_distance_map;
        // Either octree, either leap, any mode: one copy, with the scalar kernel.
        case Traversal::Octree:
        case Traversal::HalfSkewed: return trace_octree_scalar;
    }
    return nullptr;
}

struct TileJob {
    const PreparedRender *prepared;
    TraceRay trace;                // nullptr: NoneRuns
    bool skewed, exact;            // the octree traversal's choices
    LaneTile lanes;                // the kernel's traversal across rays, or nullptr
    RowRays rays;
    IntegrateRun integrate;
    IntegrateBatch across;         // its integrator across rays, or nullptr
    unsigned char *pixels;
    TileGrid grid;
    Engine *engine;
};

// Every ray of a rectangle of pixels: set-up, traversal, the level's integrator, pixel store.
template <bool Dense>
void render_rect(const TileJob &job, PixelRect rect, WorkerCounters &totals) {
    const PreparedRender &pr = *job.prepared;
    const RenderSetup &rs = pr.setup;
    const size_t pixel = pr.float_pixels ? 16 : 4;
    Ray rays[kTileSize];
    RayGate gate(pr.control, totals.samples);
    for (uint32_t y = rect.y0; y < rect.y1; ++y) {
        unsigned char *row = job.pixels + size_t(y) * pr.stride;
        job.rays(pr, rect.x0, rect.x1 - rect.x0, y, rays);  // bounded where pr.bounds is active
        for (uint32_t x = rect.x0; x < rect.x1; ++x) {
            if (!gate.open(totals.samples)) return;  // the image is overwritten (render_image)
            const Ray &ray = rays[x - rect.x0];
            RayAccum acc{};
            if (ray.count > 0) {
                RayCounters counters(totals);
                ++counters.rays_hit;
                start_ray(rs, acc);
                if (Dense) {
                    NoneRuns source(rs, ray, acc);
                    trace_ray(rs, ray, source, job.integrate, acc, counters);
                } else {
                    job.trace(rs, ray, acc, job.integrate, counters, job.skewed, job.exact);
                }
            }
            store_pixel(acc.rgba, pr.options.background, pr.float_pixels, row + x * pixel);
        }
    }
    gate.flush(totals.samples);
}

uint32_t pixel_bytes(hso_pixel_format f) { return f == HSO_FORMAT_RGBA32F ? 16u : 4u; }

hso_status check_image(const hso_image &im, size_t *stride) {
    if (!im.pixels) return HSO_ERROR_NULL_POINTER;
    const uint32_t format = enum_bits(im.format);
    if (format > HSO_FORMAT_RGBA32F) return HSO_ERROR_INVALID_ENUM;
    if (im.width < 1 || im.height < 1 || im.width > HSO_MAX_IMAGE_DIM || im.height > HSO_MAX_IMAGE_DIM)
        return HSO_ERROR_INVALID_IMAGE;
    const size_t tight = size_t(im.width) * pixel_bytes(hso_pixel_format(format));
    *stride = im.row_stride ? im.row_stride : tight;
    if (*stride < tight || *stride % 4 != 0) return HSO_ERROR_INVALID_STRIDE;
    size_t bytes;
    if (__builtin_mul_overflow(*stride, size_t(im.height), &bytes)) return HSO_ERROR_SIZE_OVERFLOW;
    if (format == HSO_FORMAT_RGBA32F && reinterpret_cast<uintptr_t>(im.pixels) % 4 != 0)
        return HSO_ERROR_INVALID_IMAGE;
    return HSO_OK;
}

// A tile no ray of which reaches the volume (outside its footprint): the background.
void clear_rect(const PreparedRender &pr, PixelRect rect, unsigned char *pixels) {
    const float empty[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    const size_t pixel = pr.float_pixels ? 16 : 4;
    for (uint32_t y = rect.y0; y < rect.y1; ++y) {
        unsigned char *row = pixels + size_t(y) * pr.stride;
        for (uint32_t x = rect.x0; x < rect.x1; ++x) store_pixel(empty, pr.options.background, pr.float_pixels, row + x * pixel);
    }
}

void render_tile(void *raw, uint32_t tile, uint32_t worker) {
    const TileJob &job = *static_cast<const TileJob *>(raw);
    if (job.prepared->control->stop.load(std::memory_order_relaxed) != 0) return;
    WorkerCounters &counters = job.engine->scratch(worker)->counters;
    const PixelRect rect = job.grid.rect(tile), &reach = job.prepared->footprint;
    if (rect.x1 <= reach.x0 || reach.x1 <= rect.x0 || rect.y1 <= reach.y0 || reach.y1 <= rect.y0)
        clear_rect(*job.prepared, rect, job.pixels);
    else if (job.lanes)
        job.lanes(*job.prepared, rect, job.pixels, job.engine->tile_rays(worker), job.integrate, job.across, counters);
    else
        job.trace ? render_rect<false>(job, rect, counters) : render_rect<true>(job, rect, counters);
}

// The visible bins of bin_prefix (transfer_function.h) as intervals, if there are few enough.
void fill_visible_intervals(const uint32_t *bin_prefix, RenderSetup *rs) {
    int32_t n = 0;
    for (int32_t b = 0; b < 256; ++b) {
        if (bin_prefix[b + 1] == bin_prefix[b]) continue;
        if (n > 0 && rs->visible_hi[n - 1] == b - 1) {
            rs->visible_hi[n - 1] = b;
            continue;
        }
        if (n == kVisibleIntervals) return;
        rs->visible_lo[n] = rs->visible_hi[n] = b;
        ++n;
    }
    rs->visible_intervals = n;
}

void fill_setup(const Engine &e, const RenderOptions &o, RenderSetup *rs) {
    const VolumeConfig &v = e.config.volume;
    rs->volume = VolumeView(v);
    rs->fetch = voxel_fetch(v);
    rs->classifier = make_classifier(e);
    if (o.preintegrate) {
        rs->segments = make_segment_classifier(e);
        rs->interval_of_bin = e.at<const int32_t>(e.layout.seg_interval);
        const uint32_t intervals = e.tf.segment_intervals;
        rs->interval_count = intervals <= kSegmentIntervalStarts ? int32_t(intervals) : 0;
        for (int32_t k = 0; k < rs->interval_count; ++k) rs->interval_start[k] = e.tf.segment_interval_start[k];
    }
    rs->transparent =
        TransparencyBits{e.at<const uint64_t>(o.preintegrate ? e.layout.seg_range_bits : e.layout.tf_range_bits)};
    rs->visible_intervals = -1;
    if (!o.preintegrate) fill_visible_intervals(e.at<const uint32_t>(e.layout.tf_bin_prefix), rs);
    rs->projection = o.projection;
    if (o.projection != Projection::Composite) fill_extreme(e, o.projection == Projection::Maximum, &rs->extreme);
    rs->step = o.step;
    rs->termination = o.termination;
    rs->shade = o.shade;
    rs->resume = o.resume;
    float reference = v.spacing[0];
    for (int a = 1; a < 3; ++a) reference = v.spacing[a] < reference ? v.spacing[a] : reference;
    for (int a = 0; a < 3; ++a) rs->gradient_scale[a] = 0.5f * reference / v.spacing[a];
    rs->top = e.layout.levels;
    for (uint32_t l = 1; l <= e.layout.levels; ++l) {
        const uint16_t *t = e.at<const uint16_t>(e.layout.templates[l]);
        const LevelGrid &c = e.layout.conventional[l], &h = e.layout.skewed[l];
        rs->conventional[l] = OctreeLevel{e.at<const RangeNode>(c.offset), {c.n[0], c.n[1], c.n[2]}, t};
        rs->skewed[l] = OctreeLevel{e.at<const RangeNode>(h.offset), {h.n[0], h.n[1], h.n[2]}, t};
    }
    rs->distance_map = e.config.distance_map ? distance_map_for(e, o.preintegrate) : nullptr;
    rs->leaf_levels = o.resume != HSO_RESUME_HIGHEST ? nullptr
                      : e.at<const uint8_t>(o.preintegrate ? e.layout.seg_leaf_levels : e.layout.tf_leaf_levels);
    uint32_t longest = v.dims[0] > v.dims[1] ? v.dims[0] : v.dims[1];
    longest = longest > v.dims[2] ? longest : v.dims[2];
    rs->margin = leap_margin(longest);
}

}  // namespace

hso_status prepare_render(Engine *e, const hso_render_desc *desc, const hso_image *image,
                          PreparedRender *out, RenderPlan *plan) {
    if (!desc || !image) return HSO_ERROR_NULL_POINTER;
    if (hso_status s = resolve_options(*e, *desc, &out->options); s != HSO_OK) return s;
    *plan = plan_render(*e, out->options);
    if (hso_status s = check_image(*image, &out->stride); s != HSO_OK) return s;
    const ByteSpan pixels = image_span(image->pixels, out->stride, image->width, image->height,
                                       pixel_bytes(hso_pixel_format(enum_bits(image->format))));
    if (pixels.overlaps(ByteSpan::of(e->base, e->layout.total)) || pixels.overlaps(voxel_span(e->config.volume)))
        return HSO_ERROR_OVERLAP;
    out->space = make_ray_space(e->config.volume);
    if (hso_status s = resolve_clipping(*desc, e->config.volume, &out->space); s != HSO_OK) return s;
    if (hso_status s = resolve_camera(desc->camera, out->space, image->width, image->height, &out->camera);
        s != HSO_OK)
        return s;
    if (!e->tf.set) return HSO_ERROR_NO_TRANSFER_FUNCTION;
    out->footprint = footprint(out->camera, out->space);
    out->float_pixels = enum_bits(image->format) == HSO_FORMAT_RGBA32F;
    bake_for_step(e, out->options.step);
    if (out->options.preintegrate) bake_segments_for_step(e, out->options.step);
    out->setup = RenderSetup{};
    fill_setup(*e, out->options, &out->setup);
    out->lane_octree = e->lane_octree;
    build_ray_bounds(e, *out, *plan, &out->bounds);
    for (uint32_t w = 0; w < e->config.workers; ++w) e->scratch(w)->counters = WorkerCounters{};
    return HSO_OK;
}

void sum_counters(const Engine &e, uint64_t rays, hso_render_stats *stats) {
    WorkerCounters c{};
    for (uint32_t w = 0; w < e.config.workers; ++w) c += e.scratch(w)->counters;
    hso_render_stats s{};
    s.rays = rays;
    s.rays_hit = c.rays_hit;
    s.lattice_points = c.lattice_points;
    s.samples = c.samples;
    s.node_visits = c.node_visits;
    s.level_shifts_down = c.shifts_down;
    s.level_shifts_up = c.shifts_up;
    s.leaps = c.leaps;
    s.skipped = c.skipped;
    s.runs = c.runs;
    s.terminated = c.terminated;
    *stats = s;
}

// After the workers are done: whether the render stopped early (a stopped render's image is
// the background everywhere, so what it holds never depends on how far the workers got).
hso_status stopped(const Engine &e, const PreparedRender &pr, const RenderControl &control, const hso_image *image,
                   hso_render_stats *stats) {
    const uint32_t stop = control.stop.load(std::memory_order_relaxed);
    hso_status s = HSO_OK;
    if (control.max_samples) {  // decided on the exact total: the same for every schedule
        WorkerCounters c{};
        for (uint32_t w = 0; w < e.config.workers; ++w) c += e.scratch(w)->counters;
        if ((stop & kStopOverBudget) || c.samples > control.max_samples) s = HSO_ERROR_WORK_LIMIT;
    }
    if (s == HSO_OK && (stop & kStopCancelled)) s = HSO_ERROR_CANCELLED;
    if (s == HSO_OK) return s;
    clear_rect(pr, PixelRect{0, 0, image->width, image->height}, static_cast<unsigned char *>(image->pixels));
    if (stats) *stats = hso_render_stats{};
    return s;
}

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats) {
    const uint64_t start = platform::clock_ns();
    PreparedRender pr;
    RenderPlan plan;
    if (hso_status s = prepare_render(e, desc, image, &pr, &plan); s != HSO_OK) return s;
    TileJob job{};
    job.engine = e;
    job.prepared = &pr;
    job.trace = trace_function(plan.traversal);
    job.skewed = plan.traversal == Traversal::HalfSkewed;
    job.exact = plan.exact;
    job.lanes = plan.lanes;
    job.rays = e->kernel->rays;
    job.integrate = plan.integrate;
    job.across = plan.across;
    job.pixels = static_cast<unsigned char *>(image->pixels);
    job.grid = TileGrid::of(image->width, image->height);
    RenderControl control{desc->cancel, desc->max_samples, {0}, {0}};
    pr.control = &control;
    if (control.cancel && __atomic_load_n(control.cancel, __ATOMIC_RELAXED) != 0) control.stop = kStopCancelled;
    jobs_run(&e->jobs, render_tile, &job, job.grid.count);
    if (hso_status s = stopped(*e, pr, control, image, stats); s != HSO_OK) return s;
    if (stats) {
        sum_counters(*e, uint64_t(image->width) * image->height, stats);
        stats->nanoseconds = platform::clock_ns() - start;
    }
    return HSO_OK;
}

}  // namespace hso
