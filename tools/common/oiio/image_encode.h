// Encoding an image into memory through OpenImageIO, in the format a path's extension names.
// Nothing here touches a file: replace_file writes the bytes (which is what lets every write be
// checked, and keeps libjpeg's and libpng's own error handling away from the file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {

struct ImageLayout {
    uint32_t width = 0, height = 0;
    int channels = 4;       // RGBA: the alpha channel is the fourth
    bool is_float = false;  // float samples, else uint8
};

// The extension of path's last component, lower case, without the dot; "" if it has none.
std::string image_extension(const std::string &path);

// Throws UsageError naming path unless its extension names a format OpenImageIO can encode to
// memory (not every writer takes an IOProxy: those that do not would write the file
// themselves). Needs no image size.
void check_image_format(const std::string &path);

// Throws UsageError naming path unless that format takes an image of this layout (e.g. .hdr
// refuses four channels): the encoder is really opened with the real spec, into memory, and
// closed. Some encoders fill an unwritten image with black on close (JPEG): a little CPU, done
// once per output, before any rendering.
void check_image_encodable(const std::string &path, const ImageLayout &layout);

// The encoded file's bytes; throws ToolError naming path if the encoder fails.
std::vector<unsigned char> encode_image(const std::string &path, const ImageLayout &layout, const void *pixels);

}  // namespace hso_tools
