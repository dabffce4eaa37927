#include "image_read.h"

#include <OpenImageIO/imageio.h>

#include "common/core/tool_error.h"
#include "common/oiio/image_claim.h"

namespace hso_bench {

std::vector<float> read_rgba32f(const std::string &path, uint32_t *width, uint32_t *height) {
    // The claimed size is checked against the file and a memory cap before the allocation.
    auto in = hso_tools::open_image_checked(path);
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.nchannels != 4 || spec.width <= 0 || spec.height <= 0)
        throw hso_tools::ToolError(path + ": expected an RGBA image");
    // The files hso-render writes are float EXR: reading them as FLOAT converts nothing.
    if (spec.format != OIIO::TypeDesc::FLOAT) throw hso_tools::ToolError(path + ": not a float image");
    std::vector<float> pixels(size_t(spec.width) * size_t(spec.height) * 4);
    if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()))
        throw hso_tools::ToolError("cannot read " + path + ": " + in->geterror());
    in->close();
    *width = uint32_t(spec.width);
    *height = uint32_t(spec.height);
    return pixels;
}

}  // namespace hso_bench
