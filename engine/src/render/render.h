// hso_render's work after the API layer has checked the engine: validate the render desc and
// image, set up the traversal, render 16x16 tiles on all workers (traversal + the engine's
// kernel) and sum the counters.
#pragma once

#include <cstdint>

#include "arena/engine.h"
#include "kernel/kernel.h"
#include "setup/render_setup.h"

namespace hso {


// The image cut into kTileSize squares numbered row by row, one job each; edge tiles are cut
// short at the image's border.
struct TileGrid {
    uint32_t width, height, tiles_x, count;
    static TileGrid of(uint32_t w, uint32_t h) {
        const uint32_t tx = (w + kTileSize - 1) / kTileSize;
        return {w, h, tx, tx * ((h + kTileSize - 1) / kTileSize)};
    }
    PixelRect rect(uint32_t tile) const {
        PixelRect r;
        r.x0 = (tile % tiles_x) * kTileSize;
        r.y0 = (tile / tiles_x) * kTileSize;
        r.x1 = r.x0 + kTileSize < width ? r.x0 + kTileSize : width;
        r.y1 = r.y0 + kTileSize < height ? r.y0 + kTileSize : height;
        return r;
    }
};

// Validates desc and image against the engine, bakes the transfer function for the step and
// clears the workers' counters. Writes nothing to the image.
hso_status prepare_render(Engine *e, const hso_render_desc *desc, const hso_image *image,
                          PreparedRender *out);

// The engine's integrator (its SIMD level, its voxel type) for the render's mode: compositing
// points or segments, with or without shading, or a projection.
IntegrateRun integrator(const Engine &e, const RenderOptions &o);

// The kernel's traversal of many rays at once (one per lane), where the engine's level has one
// for the render's accelerator (octree, half-skewed, distance map) and its structure fits 32-bit
// lanes; else nullptr.
LaneTile lane_tile(const Engine &e, const PreparedRender &pr);

// Sums the workers' counters into stats (nanoseconds left to the caller).
void sum_counters(const Engine &e, uint64_t rays, hso_render_stats *stats);

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats);

}  // namespace hso
