// Writing rendered images through OpenImageIO. The file appears whole or not at all: the image
// goes to a temporary file beside the target, which is renamed over it only after a clean close.
#pragma once

#include <cstdint>
#include <string>

namespace hso_tools {

// True for extensions that keep float pixels (.exr, .tif, .tiff): render those in RGBA32F.
bool wants_float_pixels(const std::string &path);
// Throws ToolError if the extension is unknown to OpenImageIO or writing fails.
void check_image_path(const std::string &path);
// Writes width x height RGBA pixels (premultiplied): floats if is_float, else uint8.
void write_image(const std::string &path, uint32_t width, uint32_t height, const void *pixels,
                 bool is_float);

}  // namespace hso_tools
