// hso_render's work after the API layer has checked the engine: validate the render desc and
// image, set up the traversal, render 16x16 tiles on all workers and sum the counters.
#pragma once

#include "engine.h"

namespace hso {

constexpr uint32_t kTileSize = 16;

hso_status render_image(Engine *e, const hso_render_desc *desc, const hso_image *image,
                        hso_render_stats *stats);

}  // namespace hso
