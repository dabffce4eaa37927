// Reading an image another process wrote (the baseline section's EXR files) back as RGBA32F, to
// compare it with another bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_bench {

// The four channels of every pixel as floats, row 0 first; *width and *height set. Throws
// ToolError if the file cannot be read or has no four channels.
std::vector<float> read_rgba32f(const std::string &path, uint32_t *width, uint32_t *height);

}  // namespace hso_bench
