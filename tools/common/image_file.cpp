#include "image_file.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cstdio>

#include "tool_error.h"

namespace hso_tools {

static std::string extension(const std::string &path) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char &c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

bool wants_float_pixels(const std::string &path) {
    const std::string e = extension(path);
    return e == "exr" || e == "tif" || e == "tiff";
}

void check_image_path(const std::string &path) {
    const std::string e = extension(path);
    if (e.empty()) throw UsageError(path + ": give the output an extension (.png, .exr, .tif)");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw UsageError(path + ": OpenImageIO cannot write ." + e + " files");
}

void write_image(const std::string &path, uint32_t width, uint32_t height, const void *pixels,
                 bool is_float) {
    // Same directory (so rename is atomic), same extension (OpenImageIO picks the format by it).
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string temp = dir + ".hso-tmp-" + std::to_string(getpid()) + "." + extension(path);
    auto out = OIIO::ImageOutput::create(temp);
    if (!out) throw ToolError(path + ": OpenImageIO cannot write this format");
    OIIO::ImageSpec spec(int(width), int(height), 4, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 3;
    bool ok = out->open(temp, spec);
    ok = ok && out->write_image(is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8, pixels);
    ok = out->close() && ok;
    if (!ok) {
        const std::string why = out->geterror();
        std::remove(temp.c_str());
        throw ToolError(path + ": cannot write image (" + why + ")");
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        std::remove(temp.c_str());
        throw ToolError(path + ": cannot move the finished image into place");
    }
}

}  // namespace hso_tools
