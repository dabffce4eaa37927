// hso_render's work after the API layer has checked the engine: validate the render desc and
// image, set up the traversal, render 16x16 tiles on all workers (traversal + the engine's
// kernel) and sum the counters.
#pragma once

#include <cstdint>

#include "arena/engine.h"
#include "kernel/kernel.h"
#include "render/render_plan.h"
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

// Validates desc and image against the engine, plans the render (render_plan.h), bakes the
// transfer function for the step, sets up the kernels' view and clears the workers' counters.
// Writes nothing to the image.
hso_status prepare_render(Engine *e, const hso_render_desc *desc, const hso_image *image,
                          PreparedRender *out, RenderPlan *plan);

// Sums the workers' counters into stats (nanoseconds left to the caller).
void sum_counters(const Engine &e, uint64_t rays, hso_render_stats *stats);

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats);

}  // namespace hso
