// hso-render --max-memory SIZE / --bricks N: the render of a volume larger than memory, brick by
// brick in this process (common/zlib/brick_render.h), with hso-render's options, output and --json.
#pragma once

#include <cstdint>

#include "common/core/render_options.h"

namespace hso_tools {

struct BrickCommand {
    uint64_t max_memory = 0;  // --max-memory (0: not given)
    uint32_t bricks = 0;      // --bricks (0: not given)
};

// Renders and writes as hso-render does; returns the exit code, throws ToolError.
int render_in_bricks(const RenderOptions &options, const BrickCommand &command);

}  // namespace hso_tools
