#include "common/oiio/image_claim.h"

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_tools {

uint64_t max_claimable_bytes(const std::string &format_name, uint64_t file_bytes) {
    const uint64_t ratio = format_name == "png" ? 1032 : 65536;
    return file_bytes > UINT64_MAX / ratio ? UINT64_MAX : file_bytes * ratio;
}

std::unique_ptr<OIIO::ImageInput> open_image_checked(const std::string &path) {
    const uint64_t file_bytes = check_regular_file(path);  // OpenImageIO opens by name
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw ToolError(path + ": cannot read the image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec &spec = in->spec();
    const std::string claim = std::to_string(spec.width) + "x" + std::to_string(spec.height) + " image of " +
                              std::to_string(spec.nchannels) + " channels";
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.depth > 1 || spec.deep)
        throw ToolError(path + ": unsupported image size: its header claims a " + claim +
                        (spec.depth > 1 ? " and depth " + std::to_string(spec.depth) : "") +
                        (spec.deep ? " (deep)" : ""));
    // Each factor is below 2^31, so neither product overflows 64 bits.
    const uint64_t pixels = uint64_t(spec.width) * uint64_t(spec.height);
    const uint64_t values = pixels > kMaxImageValues ? kMaxImageValues + 1 : pixels * uint64_t(spec.nchannels);
    if (values > kMaxImageValues)
        throw ToolError(path + ": its header claims a " + claim + ", more than the " +
                        std::to_string(kMaxImageValues) + " sample values (16384x16384 RGBA) this tool reads");
    // At the file's own sample types (channels may differ): what the decoder itself holds.
    const uint64_t native = pixels * uint64_t(spec.pixel_bytes(true));
    if (native > max_claimable_bytes(in->format_name(), file_bytes))
        throw ToolError(path + ": its header claims a " + claim + " (" + std::to_string(native) +
                        " bytes of samples), more than a " + std::to_string(file_bytes) + "-byte " +
                        in->format_name() + " file can hold");
    return in;
}

}  // namespace hso_tools
