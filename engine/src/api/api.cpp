// The C API: argument checks, the busy guard, and the calls into the pipeline.
#include <atomic>
#include <cstring>
#include <new>
#include <type_traits>

#include "arena/engine.h"
#include "arena/plan_layout.h"
#include "base/byte_spans.h"
#include "base/config.h"
#include "build/distance_map.h"
#include "build/leaf_levels.h"
#include "build/octree_build.h"
#include "build/transfer_function.h"
#include "hso_platform/clock.h"
#include "kernel/kernel.h"
#include "render/render.h"
#include "render/render_plan.h"

using namespace hso;

namespace {

static_assert(std::is_trivially_destructible_v<Engine>, "the engine is dropped, never destroyed");

Engine *live(hso_engine *handle) {
    Engine *e = reinterpret_cast<Engine *>(handle);
    return e && e->magic == kEngineMagic ? e : nullptr;
}

// Holds the engine's busy flag for one call; a second, overlapping call is refused.
class BusyGuard {
   public:
    explicit BusyGuard(Engine *e) : e_(e) {
        uint32_t expected = 0;
        acquired_ = e_->busy.compare_exchange_strong(expected, 1, std::memory_order_acquire);
    }
    ~BusyGuard() {
        if (acquired_) e_->busy.store(0, std::memory_order_release);
    }
    bool acquired() const { return acquired_; }

   private:
    Engine *e_;
    bool acquired_;
};

void fill_requirements(const Layout &l, hso_memory_requirements *out) {
    out->size = l.total;
    out->alignment = kArenaAlignment;
    out->octree_bytes = l.conventional_bytes;
    out->half_skewed_bytes = l.skewed_bytes;
    out->template_bytes = l.template_bytes;
    out->transfer_function_bytes = l.tf_bytes;
    out->distance_map_bytes = l.dm_bytes;
    out->scratch_bytes = l.scratch_bytes;
}

}  // namespace

extern "C" {

const char *hso_status_string(hso_status status) {
    switch (status) {
        case HSO_OK: return "ok";
        case HSO_ERROR_NULL_POINTER: return "a required pointer is NULL";
        case HSO_ERROR_INVALID_ARGUMENT: return "an argument is NaN, infinite or out of range";
        case HSO_ERROR_INVALID_ENUM: return "an enum field holds an unknown value";
        case HSO_ERROR_INVALID_DIMS: return "a volume dimension is 0 or larger than HSO_MAX_DIM";
        case HSO_ERROR_INVALID_SPACING: return "a voxel spacing is not finite and positive, or the spacings differ by more than 1000x";
        case HSO_ERROR_INVALID_STRIDE: return "a stride is too small or not a multiple of the element size";
        case HSO_ERROR_SIZE_OVERFLOW: return "a size computation overflows";
        case HSO_ERROR_OUT_OF_MEMORY: return "the memory block is smaller than required";
        case HSO_ERROR_MISALIGNED: return "the memory block is not aligned as required";
        case HSO_ERROR_INVALID_TRANSFER_FUNCTION: return "invalid transfer function (entry count, window or values)";
        case HSO_ERROR_NO_TRANSFER_FUNCTION: return "no transfer function has been set";
        case HSO_ERROR_INVALID_CAMERA: return "degenerate camera (position equals target, or up is parallel to the view)";
        case HSO_ERROR_INVALID_IMAGE: return "invalid image (size 0 or too large, or misaligned pixels)";
        case HSO_ERROR_NOT_BUILT: return "the engine was created without the structure this accelerator needs";
        case HSO_ERROR_BUSY: return "another call is running on this engine";
        case HSO_ERROR_THREAD: return "the worker thread could not be started";
        case HSO_ERROR_SIMD_UNSUPPORTED: return "this CPU (or build) lacks the SIMD level the engine desc asks for";
        case HSO_ERROR_OVERLAP: return "two buffers overlap (engine block, voxels, image or transfer-function table)";
        case HSO_ERROR_BLOCK_IN_USE: return "the memory block holds a live engine (destroy it first)";
        case HSO_ERROR_CANCELLED: return "the render was cancelled";
        case HSO_ERROR_WORK_LIMIT: return "the render needs more samples than max_samples allows";
        case HSO_ERROR_INVALID_BRICK:
            return "invalid brick (outside the global volume, owning voxels without their ghost layer, shaded "
                   "with one, or brick fields without global_dims)";
        case HSO_ERROR_INVALID_ORIENTATION: return "invalid volume orientation (direction not orthonormal, or not finite)";
        default: return "unknown status";
    }
}

uint32_t hso_version(void) { return HSO_VERSION; }

hso_status hso_engine_memory_requirements(const hso_engine_desc *desc, hso_memory_requirements *out) {
    if (!out) return HSO_ERROR_NULL_POINTER;
    *out = hso_memory_requirements{};
    EngineConfig cfg;
    if (hso_status s = resolve_engine_desc(desc, &cfg); s != HSO_OK) return s;
    Layout l;
    if (hso_status s = plan_layout(cfg, &l); s != HSO_OK) return s;
    fill_requirements(l, out);
    return HSO_OK;
}

hso_status hso_engine_create(const hso_engine_desc *desc, void *memory, size_t memory_size,
                             hso_engine **out_engine) {
    if (!out_engine) return HSO_ERROR_NULL_POINTER;
    *out_engine = nullptr;
    EngineConfig cfg;
    if (hso_status s = resolve_engine_desc(desc, &cfg); s != HSO_OK) return s;
    Layout layout;
    if (hso_status s = plan_layout(cfg, &layout); s != HSO_OK) return s;
    if (!memory) return HSO_ERROR_NULL_POINTER;
    if (memory_size < layout.total) return HSO_ERROR_OUT_OF_MEMORY;
    if (reinterpret_cast<uintptr_t>(memory) % kArenaAlignment != 0) return HSO_ERROR_MISALIGNED;
    if (ByteSpan::of(memory, layout.total).overlaps(voxel_span(cfg.volume))) return HSO_ERROR_OVERLAP;
    // Placing a new engine over a live one would reset the job system its worker is blocked
    // in. The magic sits at the block's start; destroy clears it.
    uint64_t magic;
    std::memcpy(&magic, memory, sizeof magic);
    if (magic == kEngineMagic) return HSO_ERROR_BLOCK_IN_USE;

    Engine *e = new (memory) Engine{};
    e->config = cfg;
    e->layout = layout;
    e->base = static_cast<unsigned char *>(memory);
    e->kernel = kernel_for(cfg.simd);  // resolve_engine_desc checked that it exists
    if (!jobs_start(&e->jobs, cfg.workers)) return HSO_ERROR_THREAD;
    uint64_t t0 = platform::clock_ns();
    scan_value_range(e);
    build_conventional_octree(e);
    uint64_t t1 = platform::clock_ns();
    e->octree_build_ns = t1 - t0;
    build_half_skewed_octree(e);
    e->skewed_build_ns = platform::clock_ns() - t1;
    build_distance_templates(e);
    describe_lane_octree(e);
    e->magic = kEngineMagic;
    *out_engine = reinterpret_cast<hso_engine *>(e);
    return HSO_OK;
}

void hso_engine_destroy(hso_engine *engine) {
    Engine *e = live(engine);
    if (!e) return;
    jobs_stop(&e->jobs);
    e->magic = 0;  // later calls with this handle are refused (the Engine is trivially destructible)
}

hso_status hso_engine_set_transfer_function(hso_engine *engine, const hso_transfer_function_desc *tf) {
    Engine *e = live(engine);
    if (!e) return engine ? HSO_ERROR_INVALID_ARGUMENT : HSO_ERROR_NULL_POINTER;
    BusyGuard guard(e);
    if (!guard.acquired()) return HSO_ERROR_BUSY;
    // Before the values are read: a table inside the block is the engine's memory, not a table.
    if (tf && tf->rgba && tf->entry_count <= HSO_MAX_TRANSFER_FUNCTION_ENTRIES &&
        ByteSpan::of(tf->rgba, 4 * sizeof(float) * tf->entry_count).overlaps(ByteSpan::of(e->base, e->layout.total)))
        return HSO_ERROR_OVERLAP;
    if (hso_status s = validate_transfer_function(tf); s != HSO_OK) return s;
    const uint64_t t0 = platform::clock_ns();
    store_transfer_function(e, tf);
    build_leaf_levels(e);
    decide_projection_traversals(e);
    const uint64_t t1 = platform::clock_ns();
    e->tf_ns = t1 - t0;
    if (e->config.distance_map) {
        build_distance_maps(e);
        e->dm_ns = platform::clock_ns() - t1;
    }
    return HSO_OK;
}

hso_status hso_render(hso_engine *engine, const hso_render_desc *desc, const hso_image *image,
                      hso_render_stats *stats) {
    if (stats) *stats = hso_render_stats{};
    Engine *e = live(engine);
    if (!e) return engine ? HSO_ERROR_INVALID_ARGUMENT : HSO_ERROR_NULL_POINTER;
    BusyGuard guard(e);
    if (!guard.acquired()) return HSO_ERROR_BUSY;
    // BRICKS in hso.h: a brick with one ghost layer renders, but not shaded.
    if (desc && enum_bits(desc->shading) == HSO_SHADING_PHONG && !e->config.volume.shading_ghosts)
        return HSO_ERROR_INVALID_BRICK;
    return render_image(e, desc, image, stats);
}

hso_status hso_engine_get_info(const hso_engine *engine, hso_engine_info *out) {
    if (!out) return HSO_ERROR_NULL_POINTER;
    *out = hso_engine_info{};
    const Engine *e = live(const_cast<hso_engine *>(engine));
    if (!e) return engine ? HSO_ERROR_INVALID_ARGUMENT : HSO_ERROR_NULL_POINTER;
    for (int a = 0; a < 3; ++a) out->dims[a] = e->config.volume.dims[a];
    out->worker_count = e->config.workers;
    out->octree_levels = e->layout.levels;
    const bool is_float = e->config.volume.type == HSO_VOXEL_FLOAT32;
    out->value_min = is_float ? e->float_min : float(e->value_min);
    out->value_max = is_float ? e->float_max : float(e->value_max);
    out->octree_nodes = e->layout.conventional_nodes;
    out->half_skewed_nodes = e->layout.skewed_nodes;
    out->memory_size = e->layout.total;
    out->octree_build_ns = e->octree_build_ns;
    out->half_skewed_build_ns = e->skewed_build_ns;
    out->transfer_function_ns = e->tf_ns;
    out->distance_map_ns = e->dm_ns;
    out->simd = e->config.simd;
    out->simd_lanes = e->kernel->lanes;
    return HSO_OK;
}

}  // extern "C"
