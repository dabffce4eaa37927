// The pictures and floors both peer sections show: an 8-bit copy of an image as a display would
// hold it, and the scene-match picture (hso | peer | difference).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_bench {

// Premultiplied RGBA over black, each channel rounded to 8 bits, as floats: scored against the
// float original it is the floor of any rounded 8-bit image's RMSE.
std::vector<float> quantised(const std::vector<float> &image);

// hso | peer | |difference| x 10 (largest channel, grey), RGB over black, to a PNG. Throws
// ToolError if it cannot be written.
void write_side_by_side(const std::string &path, const std::vector<float> &hso, const std::vector<float> &peer,
                        uint32_t size);

}  // namespace hso_bench
