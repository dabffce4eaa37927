// hso_render's work after the API layer has checked the engine: validate the render desc and
// image, set up the traversal, render 16x16 tiles on all workers and sum the counters.
#pragma once

#include "camera.h"
#include "engine.h"
#include "render_setup.h"

namespace hso {

constexpr uint32_t kTileSize = 16;

// The image cut into kTileSize squares numbered row by row, one job each; edge tiles are cut
// short at the image's border.
struct TileGrid {
    uint32_t width, height, tiles_x, count;
    static TileGrid of(uint32_t w, uint32_t h) {
        const uint32_t tx = (w + kTileSize - 1) / kTileSize;
        return {w, h, tx, tx * ((h + kTileSize - 1) / kTileSize)};
    }
    // Pixels [x0, x1) x [y0, y1) of one tile.
    void bounds(uint32_t tile, uint32_t *x0, uint32_t *y0, uint32_t *x1, uint32_t *y1) const {
        *x0 = (tile % tiles_x) * kTileSize;
        *y0 = (tile / tiles_x) * kTileSize;
        *x1 = *x0 + kTileSize < width ? *x0 + kTileSize : width;
        *y1 = *y0 + kTileSize < height ? *y0 + kTileSize : height;
    }
};

// The render desc with defaults applied.
struct RenderOptions {
    float step, termination, background[4];
    bool shade;
    hso_accelerator accel;
    bool exact;
    hso_resume resume;
    bool jitter;
};

// Everything one render needs, checked and resolved; shared with the benchmark's oracle.
struct PreparedRender {
    RenderOptions options;
    RenderSetup setup;
    CameraFrame camera;
    RaySpace space;
    size_t stride;           // image row stride in bytes
    bool float_pixels;
};

// Validates desc and image against the engine, bakes the transfer function for the step and
// clears the workers' counters. Writes nothing to the image.
hso_status prepare_render(Engine *e, const hso_render_desc *desc, const hso_image *image,
                          PreparedRender *out);

// Final pixel: the ray's colour over the background, stored as RGBA32F or RGBA8.
void store_pixel(const float rgba[4], const float background[4], bool float_pixels, unsigned char *px);

// Sums the workers' counters into stats (nanoseconds left to the caller).
void sum_counters(const Engine &e, uint64_t rays, hso_render_stats *stats);

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats);

}  // namespace hso
