#include "common/zlib/brick_render.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "common/core/byte_size.h"
#include "common/core/engine_session.h"
#include "common/core/process_memory.h"
#include "common/core/progress.h"
#include "common/core/render_options.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_box.h"
#include "common/zlib/volume_scan.h"

namespace hso_tools {

namespace {

// Kept free beside the budget: the box reader's and zlib's buffers, the stacks the engine's
// worker touches, and the allocator's slack between one brick's release and the next's.
constexpr uint64_t kReserveBytes = uint64_t(8) << 20;
// The most bricks a limit may ask for: beyond that a brick is mostly ghost layers.
constexpr uint32_t kMaxBricks = 1u << 16;
constexpr uint32_t kGhosts = 2;  // shading's gradients read two layers beyond the owned voxels

double ms_since(double start) { return (seconds_now() - start) * 1e3; }

}  // namespace

BrickRenderer::BrickRenderer(const std::string &path, const VolumeOverrides &overrides, const BrickSettings &settings)
    : source_(path, overrides), settings_(settings), grid_(source_.info().dims) {
    if (!settings_.max_memory && !settings_.bricks)
        throw UsageError("brick rendering needs a memory limit or a brick count");
    report_.memory_limit = settings_.max_memory;
    report_.work_grid_bytes = grid_.bytes();
    const double start = seconds_now();
    // Slabs of the pass: a sixteenth of the limit, at most 32 MiB (one slice at the least).
    const uint64_t slab = std::min<uint64_t>(uint64_t(32) << 20, settings_.max_memory ? settings_.max_memory / 16 : ~0ull);
    if (source_.compressed()) {
        const std::string dir = settings_.temp_dir.empty() ? default_temporary_directory() : settings_.temp_dir;
        copy_ = std::make_unique<PayloadCopy>(dir, source_.payload_bytes(), path + " (compressed) read brick by brick",
                                              false);
        report_.decoded_copy = true;
        report_.copy_dir = dir;
        report_.copy_bytes = source_.payload_bytes();
        report_.copy_in_memory = copy_->in_memory();
        if (settings_.note)
            settings_.note("decoding " + path + " once into a temporary file of " + byte_size_text(report_.copy_bytes) +
                           " in " + dir + " (removed on exit), from which each brick reads only its bytes" +
                           (report_.copy_in_memory ? "; that directory is in memory (tmpfs), so the copy takes RAM: "
                                                     "--temp-dir DIR on a disk keeps it out"
                                                   : ""));
        report_.scan_bytes_read = decode_to_copy(&source_, copy_.get(), &grid_, slab);
    } else {
        report_.scan_bytes_read = scan_slices(source_, &grid_, 0, source_.info().dims[2], slab);
    }
    report_.scan_ms = ms_since(start);
#ifdef __GLIBC__
    malloc_trim(0);  // the slabs' memory, which glibc may keep for reuse, is not the baseline's
#endif
    report_.baseline_bytes = resident_bytes();
}

BrickRenderer::~BrickRenderer() = default;

uint64_t BrickRenderer::brick_bytes(const Brick &b) const {
    VolumeFile shape = source_.info();
    shape.storage.clear();
    for (int a = 0; a < 3; ++a) {
        shape.dims[a] = b.stored.end[a] - b.stored.first[a];
        shape.global_dims[a] = source_.info().dims[a];
        shape.box_first[a] = b.stored.first[a];
    }
    return shape.voxel_count() * shape.voxel_bytes() +
           engine_bytes(shape, settings_.workers, settings_.levels, settings_.distance_map, settings_.simd, &b.owned);
}

BrickLayout BrickRenderer::plan(const WorkMap *work) {
    const uint32_t *dims = source_.info().dims;
    if (settings_.max_memory) {
        const uint64_t held = report_.baseline_bytes + kReserveBytes;
        if (settings_.max_memory <= held + (uint64_t(1) << 20))
            throw UsageError("--max-memory " + byte_size_text(settings_.max_memory) + " leaves nothing for the voxels: " +
                             "the process holds " + byte_size_text(report_.baseline_bytes) +
                             " before the first brick (code, libraries, the work grid) and keeps " +
                             byte_size_text(kReserveBytes) + " for buffers");
        report_.brick_budget = settings_.max_memory - held;
    }
    const auto largest = [&](const BrickLayout &l) {
        uint64_t most = 0;
        for (const Brick &b : l.bricks) most = std::max(most, brick_bytes(b));
        return most;
    };
    if (settings_.bricks) {
        BrickLayout l = split_volume(dims, settings_.bricks, kGhosts, work);
        report_.largest_brick_bytes = largest(l);
        if (settings_.max_memory && report_.largest_brick_bytes > report_.brick_budget)
            throw ToolError(std::to_string(settings_.bricks) + " bricks: the largest needs " +
                            byte_size_text(report_.largest_brick_bytes) + " (voxels and engine), more than the " +
                            byte_size_text(report_.brick_budget) + " --max-memory leaves for a brick");
        return l;
    }
    // The fewest bricks that fit: from the whole volume's need over the budget upwards, growing
    // by a tenth at a time (cut by work, bricks are uneven and need more).
    Brick whole;
    for (int a = 0; a < 3; ++a) {
        whole.owned.first[a] = whole.stored.first[a] = 0;
        whole.owned.end[a] = whole.stored.end[a] = dims[a];
    }
    const uint64_t need = brick_bytes(whole);
    uint64_t count = std::max<uint64_t>(1, (need + report_.brick_budget - 1) / report_.brick_budget);
    for (;;) {
        if (count > kMaxBricks)
            throw ToolError("--max-memory " + byte_size_text(settings_.max_memory) + " is too small for this volume (" +
                            byte_size_text(need) + " of voxels and engine): even " + std::to_string(kMaxBricks) +
                            " bricks do not fit it");
        BrickLayout l;
        try {
            l = split_volume(dims, uint32_t(count), kGhosts, work);
        } catch (const ToolError &) {
            throw ToolError("--max-memory " + byte_size_text(settings_.max_memory) + " is too small for this volume: " +
                            std::to_string(count) + " bricks would be needed, more than its voxels can be cut into");
        }
        report_.largest_brick_bytes = largest(l);
        if (report_.largest_brick_bytes <= report_.brick_budget) return l;
        count = std::max(count + 1, count + count / 10);
    }
}

void BrickRenderer::render(const hso_transfer_function_desc &tf, const hso_render_desc &rd_in, uint32_t width,
                           uint32_t height, float *rgba) {
    if (rd_in.mode == HSO_MODE_MIP || rd_in.mode == HSO_MODE_MINIP || rd_in.preintegrate || tf.labels)
        throw UsageError("brick rendering takes no projection (--mode mip|minip), --preintegrate or --labels: a "
                         "projection, a pre-integrated segment or a label's nearest voxel spans bricks");
    WorkMap work;
    report_.cut_by_work = settings_.cut_by_work;
    report_.layout = settings_.cut_by_work ? cut_by_work(grid_, tf, source_.info(), rd_in, width, height,
                                                         [&](const WorkMap &w) { return plan(&w); }, &work)
                                           : plan(nullptr);
    const BrickLayout &layout = report_.layout;
    report_.order = visibility_order(layout, rd_in.camera, source_.info());
    report_.bricks.assign(layout.bricks.size(), BrickRun{});
    for (size_t b = 0; b < layout.bricks.size(); ++b) {
        report_.bricks[b].brick = layout.bricks[b];
        if (settings_.cut_by_work) report_.bricks[b].estimated_work = work.box_work(layout.bricks[b].owned);
    }
    work = WorkMap{};  // 8 bytes a cell, not to be held beside the bricks

    hso_render_desc rd = rd_in;
    std::memset(rd.background, 0, sizeof rd.background);  // bricks composite over nothing
    const size_t values = size_t(width) * height * 4;
    std::vector<float> brick_pixels(values);
    report_.image_bytes = 2 * values * sizeof(float);
    hso_image image{};
    image.pixels = brick_pixels.data();
    image.width = width;
    image.height = height;
    image.format = HSO_FORMAT_RGBA32F;
    std::fill(rgba, rgba + values, 0.0f);

    uint32_t done = 0;
    if (settings_.progress) settings_.progress(0, uint32_t(layout.bricks.size()));
    for (int index : report_.order) {
        BrickRun &run = report_.bricks[size_t(index)];
        const BoxRuns runs = box_runs(source_.info().dims, source_.sample_bytes(), run.brick.stored);
        run.payload_span = runs.end_byte() - runs.first_byte(0);
        {
            double t = seconds_now();
            BoxReadStats read;
            const VolumeFile voxels = source_.read(run.brick.stored, &read, true);
            run.load_ms = ms_since(t);
            run.file_bytes_read = read.stored_bytes + read.compressed_bytes;
            run.gap_bytes = read.gap_bytes;
            run.voxel_bytes = voxels.voxel_count() * voxels.voxel_bytes();
            t = seconds_now();
            EngineSession session(voxels, settings_.workers, settings_.levels, settings_.distance_map, settings_.simd,
                                  false, &run.brick.owned);
            run.create_ms = ms_since(t);
            run.engine_bytes = session.requirements().size;
            check(hso_engine_set_transfer_function(session.get(), &tf), "transfer function");
            check_render(hso_render(session.get(), &rd, &image, &run.stats), rd.max_samples, source_.info());
            run.render_ms = double(run.stats.nanoseconds) * 1e-6;
        }  // the brick's voxels and engine are freed here, before the next is read
#ifdef __GLIBC__
        malloc_trim(0);  // and handed back: glibc may keep a freed block of a few MiB for reuse
#endif
        // Front to back: what lies behind shows through what is in front, C += (1 - alpha) C_brick.
        for (size_t p = 0; p < values; p += 4) {
            const float behind = 1.0f - rgba[p + 3];
            for (int c = 0; c < 4; ++c) rgba[p + size_t(c)] += behind * brick_pixels[p + size_t(c)];
        }
        hso_render_stats &t = report_.totals;
        const hso_render_stats &s = run.stats;
        t.rays = s.rays, t.rays_hit += s.rays_hit, t.lattice_points += s.lattice_points, t.samples += s.samples;
        t.node_visits += s.node_visits, t.level_shifts_down += s.level_shifts_down;
        t.level_shifts_up += s.level_shifts_up, t.leaps += s.leaps, t.skipped += s.skipped, t.runs += s.runs;
        t.terminated += s.terminated, t.nanoseconds += s.nanoseconds;
        if (settings_.progress) settings_.progress(++done, uint32_t(layout.bricks.size()));
    }
    // Over the background, as the engine's last step does.
    for (size_t p = 0; p < values; p += 4) {
        const float behind = 1.0f - rgba[p + 3];
        for (int c = 0; c < 4; ++c) rgba[p + size_t(c)] += behind * rd_in.background[c];
    }
    uint64_t least = UINT64_MAX, most = 0;
    double least_work = HUGE_VAL, most_work = 0;
    for (const BrickRun &r : report_.bricks) {
        least = std::min(least, r.stats.samples);
        most = std::max(most, r.stats.samples);
        least_work = std::min(least_work, r.estimated_work);
        most_work = std::max(most_work, r.estimated_work);
    }
    report_.work_balance = most ? double(least) / double(most) : 1.0;
    report_.estimated_balance = most_work > 0 ? least_work / most_work : 1.0;
    report_.peak_resident_bytes = peak_resident_bytes();
}

void rgba8_from_float(const float *rgba, size_t values, unsigned char *out) {
    for (size_t i = 0; i < values; ++i) {
        const float v = rgba[i] > 0.0f ? (rgba[i] < 1.0f ? rgba[i] : 1.0f) : 0.0f;
        out[i] = static_cast<unsigned char>(v * 255.0f + 0.5f);
    }
}

}  // namespace hso_tools
