// Rendering a volume larger than memory in one process (hso-render --max-memory, libhso_io's
// hso_io_render_bricks): the volume is cut into bricks as hso-render-mpi cuts it (brick_layout.h:
// the same k-d tree, two ghost layers), and each brick in turn is read from the file, rendered
// on the global lattice, composited front to back in visibility order into one RGBA32F image,
// and freed before the next is read. Before the first brick, one pass over the file (a
// compressed payload: decoded once into a temporary stored copy) gives the whole volume's value
// range, to which the transfer function is fitted as hso-render fits it, and the work grid by
// which bricks can be cut to equal work (docs/LARGE.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/core/brick_layout.h"
#include "common/core/payload_copy.h"
#include "common/core/volume.h"
#include "common/core/work_grid.h"
#include "common/zlib/box_source.h"

namespace hso_tools {

struct BrickSettings {
    uint64_t max_memory = 0;  // bytes for everything but the images; 0 = no limit (give bricks)
    uint32_t bricks = 0;      // 0 = the fewest whose largest fits max_memory
    bool cut_by_work = false; // cuts by estimated work (work_grid.h) instead of voxels
    std::string temp_dir;     // a compressed payload's decoded copy; "" = default_temporary_directory()
    uint32_t workers = 2, levels = 0;
    hso_simd simd = HSO_SIMD_AUTO;
    bool distance_map = false;
    std::function<void(uint32_t done, uint32_t total)> progress;  // after each brick (may be empty)
    // Told, before a compressed payload is decoded, where its copy goes (may be empty).
    std::function<void(const std::string &note)> note;
};

// One brick's part of a render.
struct BrickRun {
    Brick brick;
    uint64_t voxel_bytes = 0, engine_bytes = 0;  // what it held
    uint64_t file_bytes_read = 0;                // from the file (or the decoded copy)
    uint64_t gap_bytes = 0;                      // of which between its rows (whole-page reads)
    uint64_t payload_span = 0;  // payload bytes from its first to its last (what a seek index would decode)
    double estimated_work = 0;  // its share of the work map (cut by work), else 0
    double load_ms = 0, create_ms = 0, render_ms = 0;
    hso_render_stats stats{};
};

struct BrickReport {
    BrickLayout layout;
    std::vector<int> order;       // front to back
    std::vector<BrickRun> bricks; // by brick index
    hso_render_stats totals{};    // summed over the bricks (nanoseconds: the sum of their renders)
    double work_balance = 1;      // smallest over largest brick's samples
    double estimated_balance = 1; // the same of the estimated work (cut by work)
    bool cut_by_work = false;
    // Memory: the limit, what the process held before the first brick (code, libraries, the
    // work grid), the budget left for a brick's voxels and engine block, the largest brick's,
    // the images' (outside the limit), and the peak resident size so far (getrusage).
    uint64_t memory_limit = 0, baseline_bytes = 0, brick_budget = 0, largest_brick_bytes = 0, image_bytes = 0;
    uint64_t peak_resident_bytes = 0;
    // The pass before the bricks: a compressed payload's decoded copy (where, how large, whether
    // that directory is in memory), the bytes read from the file, and the time it all took.
    bool decoded_copy = false, copy_in_memory = false;
    std::string copy_dir;
    uint64_t copy_bytes = 0, scan_bytes_read = 0, work_grid_bytes = 0;
    double scan_ms = 0;
};

class BrickRenderer {
   public:
    // Opens the file for box reads (volume_file.h: raw, NRRD, MetaImage, NIfTI-1 with types
    // stored unscaled) and makes the pass. Throws ToolError (UsageError for settings).
    BrickRenderer(const std::string &path, const VolumeOverrides &overrides, const BrickSettings &settings);
    ~BrickRenderer();

    // The whole volume without voxels (for the camera), with the readers' notes.
    const VolumeFile &volume() const { return source_.info(); }
    // The whole volume's finite value range, as the engine would find it in the whole volume.
    void value_range(float *value_min, float *value_max) const { grid_.value_range(value_min, value_max); }

    // Renders with `tf` and `rd` (rd.background is put behind at the end, as hso_render does)
    // into `rgba`, width x height x 4 floats, premultiplied, rows as hso_render writes them.
    // Projections, pre-integration and label maps are refused (they span bricks). The
    // transfer function should be fitted to value_range(), as hso-render fits it.
    void render(const hso_transfer_function_desc &tf, const hso_render_desc &rd, uint32_t width, uint32_t height,
                float *rgba);
    const BrickReport &report() const { return report_; }

   private:
    BrickLayout plan(const WorkMap *work);
    uint64_t brick_bytes(const Brick &b) const;

    BoxSource source_;
    BrickSettings settings_;
    WorkGrid grid_;
    std::unique_ptr<PayloadCopy> copy_;
    BrickReport report_;
};

// Premultiplied RGBA32F to RGBA8 as the engine rounds (engine/src/base/pixel.h).
void rgba8_from_float(const float *rgba, size_t values, unsigned char *out);

}  // namespace hso_tools
