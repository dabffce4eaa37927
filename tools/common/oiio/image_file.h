// Writing images: the one place the tools write image files. An image is encoded into memory
// (image_encode.h), then replace_file (replace_file.h) puts it in place all or nothing: the old
// file stays untouched unless the new one is complete, and no temporary is left behind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {

// True for extensions that keep float pixels (.exr, .tif, .tiff): render those in RGBA32F.
bool wants_float_pixels(const std::string &path);
// Throws UsageError if the extension names no format OpenImageIO can write to memory, ToolError
// if the path cannot be written (a missing directory, a directory in the way). Needs no size.
void check_image_path(const std::string &path);
// check_image_path for every path, and the format really opened with width x height x channels
// (throws UsageError naming the path if it cannot hold them, e.g. .hdr and RGBA). Call it
// before any work, so a bad output fails at once. Each directory is probed once, the format
// once per extension.
void check_image_outputs(const std::vector<std::string> &paths, uint32_t width, uint32_t height, bool is_float,
                         int channels = 4);
// Writes width x height pixels of `channels` channels (RGBA premultiplied when 4): floats if
// is_float, else uint8. Throws ToolError naming path on failure, with the old file untouched.
void write_image(const std::string &path, uint32_t width, uint32_t height, const void *pixels, bool is_float,
                 int channels = 4);

}  // namespace hso_tools
