#include "common/oiio/image_file.h"

#include <cctype>
#include <set>

#include "common/core/replace_file.h"
#include "common/oiio/image_encode.h"

namespace hso_tools {

namespace {

std::string directory_of(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

}  // namespace

bool wants_float_pixels(const std::string &path) {
    const std::string e = image_extension(path);
    return e == "exr" || e == "tif" || e == "tiff";
}

void check_image_path(const std::string &path) {
    check_image_format(path);
    check_replaceable(path, "image");
}

void check_image_outputs(const std::vector<std::string> &paths, uint32_t width, uint32_t height, bool is_float,
                         int channels) {
    std::set<std::string> formats, directories;
    for (const std::string &path : paths) {
        check_image_format(path);
        if (formats.insert(image_extension(path)).second)
            check_image_encodable(path, ImageLayout{width, height, channels, is_float});
        // One probe temporary per directory; the rest only need "not a directory in the way".
        if (directories.insert(directory_of(path)).second) check_replaceable(path, "image");
        else check_not_directory(path, "image");
    }
}

void write_image(const std::string &path, uint32_t width, uint32_t height, const void *pixels, bool is_float,
                 int channels) {
    const std::vector<unsigned char> bytes =
        encode_image(path, ImageLayout{width, height, channels, is_float}, pixels);
    replace_file(path, bytes.data(), bytes.size(), "image");
}

}  // namespace hso_tools
