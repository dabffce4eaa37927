// Rendering: see render.h. The traversal is chosen once per render (voxel type x accelerator x
// leap mode x shading are template parameters), then every ray of a tile runs through it.
#include "render.h"

#include <cmath>
#include <cstring>

#include "camera.h"
#include "hso_platform/clock.h"
#include "traverse_distance_map.h"
#include "traverse_none.h"
#include "traverse_octree.h"

namespace hso {
namespace {

using TraceFunction = void (*)(const RenderSetup &, const Ray &, RayAccum &, WorkerCounters &);

template <class T, bool Shade>
TraceFunction pick_for_type(hso_accelerator accel, bool exact) {
    switch (accel) {
        case HSO_ACCEL_NONE: return trace_none<T, Shade>;
        case HSO_ACCEL_OCTREE:
            return exact ? trace_octree<T, Shade, false, true> : trace_octree<T, Shade, false, false>;
        case HSO_ACCEL_DISTANCE_MAP: return trace_distance_map<T, Shade>;
        default:
            return exact ? trace_octree<T, Shade, true, true> : trace_octree<T, Shade, true, false>;
    }
}

template <class T>
TraceFunction pick_for_shading(hso_accelerator accel, bool exact, bool shade) {
    return shade ? pick_for_type<T, true>(accel, exact) : pick_for_type<T, false>(accel, exact);
}

TraceFunction pick_trace(hso_voxel_type type, hso_accelerator accel, bool exact, bool shade) {
    switch (type) {
        case HSO_VOXEL_UINT16: return pick_for_shading<uint16_t>(accel, exact, shade);
        case HSO_VOXEL_INT16: return pick_for_shading<int16_t>(accel, exact, shade);
        default: return pick_for_shading<uint8_t>(accel, exact, shade);
    }
}

hso_status resolve_options(const Engine &e, const hso_render_desc &d, RenderOptions *o) {
    o->step = d.step == 0.0f ? 0.5f : d.step;
    if (!(o->step >= 1.0f / 1024.0f && o->step <= 64.0f)) return HSO_ERROR_INVALID_ARGUMENT;
    o->termination = d.termination_opacity == 0.0f ? 0.99f : d.termination_opacity;
    if (!(o->termination > 0.0f && o->termination <= 1.0f)) return HSO_ERROR_INVALID_ARGUMENT;
    for (int i = 0; i < 4; ++i) {
        if (!(d.background[i] >= 0.0f && d.background[i] <= 1.0f)) return HSO_ERROR_INVALID_ARGUMENT;
        o->background[i] = d.background[i];
    }
    const uint32_t shading = enum_bits(d.shading), accel = enum_bits(d.accelerator),
                   leap = enum_bits(d.leap), resume = enum_bits(d.resume);
    if (shading > HSO_SHADING_PHONG || accel > HSO_ACCEL_DISTANCE_MAP || leap > HSO_LEAP_EXACT ||
        resume > HSO_RESUME_CLIMB)
        return HSO_ERROR_INVALID_ENUM;
    o->shade = shading == HSO_SHADING_PHONG;
    // Defaults are the fastest exact choices measured (docs/DESIGN.md, "Choosing the defaults").
    o->accel = accel == HSO_ACCEL_DEFAULT ? HSO_ACCEL_OCTREE : hso_accelerator(accel);
    o->exact = leap != HSO_LEAP_TEMPLATE;
    if (resume == HSO_RESUME_DEFAULT)
        o->resume = o->accel == HSO_ACCEL_HALF_SKEWED ? HSO_RESUME_CLIMB : HSO_RESUME_UP_ONE;
    else
        o->resume = hso_resume(resume);
    if (d.jitter > 1) return HSO_ERROR_INVALID_ARGUMENT;
    o->jitter = d.jitter == 1;
    if (o->accel == HSO_ACCEL_DISTANCE_MAP && !e.config.distance_map) return HSO_ERROR_NOT_BUILT;
    return HSO_OK;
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

struct TileJob {
    Engine *engine;
    const PreparedRender *prepared;
    TraceFunction trace;
    unsigned char *pixels;
    TileGrid grid;
};

uint8_t to_unorm8(float v) {
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
    return uint8_t(v * 255.0f + 0.5f);
}

void render_tile(void *raw, uint32_t tile, uint32_t worker) {
    const TileJob &job = *static_cast<const TileJob *>(raw);
    const PreparedRender &pr = *job.prepared;
    WorkerCounters &counters = job.engine->scratch(worker)->counters;
    uint32_t x0, y0, x1, y1;
    job.grid.bounds(tile, &x0, &y0, &x1, &y1);
    const size_t pixel = pr.float_pixels ? 16 : 4;
    for (uint32_t y = y0; y < y1; ++y) {
        unsigned char *row = job.pixels + size_t(y) * pr.stride;
        for (uint32_t x = x0; x < x1; ++x) {
            Ray ray;
            make_ray(pr.camera, pr.space, x, y, pr.setup.step, pr.options.jitter, &ray);
            RayAccum acc{{0.0f, 0.0f, 0.0f, 0.0f}};
            if (ray.count > 0) {
                ++counters.rays_hit;
                job.trace(pr.setup, ray, acc, counters);
            }
            store_pixel(acc.rgba, pr.options.background, pr.float_pixels, row + x * pixel);
        }
    }
}

void fill_setup(const Engine &e, const RenderOptions &o, RenderSetup *rs) {
    const VolumeConfig &v = e.config.volume;
    rs->volume = VolumeView(v);
    rs->classifier = make_classifier(e);
    rs->transparent = TransparencyBits{e.at<const uint64_t>(e.layout.tf_range_bits)};
    rs->step = o.step;
    rs->termination = o.termination;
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
    rs->distance_map = e.config.distance_map ? e.at<const uint8_t>(e.layout.dm_map) : nullptr;
    uint32_t longest = v.dims[0] > v.dims[1] ? v.dims[0] : v.dims[1];
    longest = longest > v.dims[2] ? longest : v.dims[2];
    rs->margin = leap_margin(longest);
}

}  // namespace

void store_pixel(const float rgba[4], const float background[4], bool float_pixels, unsigned char *px) {
    const float behind = 1.0f - rgba[3];
    float out[4];
    for (int c = 0; c < 4; ++c) out[c] = rgba[c] + behind * background[c];
    if (float_pixels) {
        std::memcpy(px, out, sizeof out);
    } else {
        for (int c = 0; c < 4; ++c) px[c] = to_unorm8(out[c]);
    }
}

hso_status prepare_render(Engine *e, const hso_render_desc *desc, const hso_image *image,
                          PreparedRender *out) {
    if (!desc || !image) return HSO_ERROR_NULL_POINTER;
    if (hso_status s = resolve_options(*e, *desc, &out->options); s != HSO_OK) return s;
    if (hso_status s = check_image(*image, &out->stride); s != HSO_OK) return s;
    out->space = make_ray_space(e->config.volume);
    if (hso_status s = resolve_camera(desc->camera, out->space, image->width, image->height, &out->camera);
        s != HSO_OK)
        return s;
    if (!e->tf.set) return HSO_ERROR_NO_TRANSFER_FUNCTION;
    out->float_pixels = enum_bits(image->format) == HSO_FORMAT_RGBA32F;
    bake_for_step(e, out->options.step);
    out->setup = RenderSetup{};
    fill_setup(*e, out->options, &out->setup);
    for (uint32_t w = 0; w < e->config.workers; ++w) e->scratch(w)->counters = WorkerCounters{};
    return HSO_OK;
}

void sum_counters(const Engine &e, uint64_t rays, hso_render_stats *stats) {
    hso_render_stats s{};
    s.rays = rays;
    for (uint32_t w = 0; w < e.config.workers; ++w) {
        const WorkerCounters &c = e.scratch(w)->counters;
        s.rays_hit += c.rays_hit;
        s.lattice_points += c.lattice_points;
        s.samples += c.samples;
        s.node_visits += c.node_visits;
        s.level_shifts_down += c.shifts_down;
        s.level_shifts_up += c.shifts_up;
        s.leaps += c.leaps;
        s.skipped += c.skipped;
        s.terminated += c.terminated;
    }
    *stats = s;
}

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats) {
    const uint64_t start = platform::clock_ns();
    PreparedRender pr;
    if (hso_status s = prepare_render(e, desc, image, &pr); s != HSO_OK) return s;
    const RenderOptions &o = pr.options;
    TileJob job{};
    job.engine = e;
    job.prepared = &pr;
    job.trace = pick_trace(e->config.volume.type, o.accel, o.exact, o.shade);
    job.pixels = static_cast<unsigned char *>(image->pixels);
    job.grid = TileGrid::of(image->width, image->height);
    jobs_run(&e->jobs, render_tile, &job, job.grid.count);
    if (stats) {
        sum_counters(*e, uint64_t(image->width) * image->height, stats);
        stats->nanoseconds = platform::clock_ns() - start;
    }
    return HSO_OK;
}

}  // namespace hso
