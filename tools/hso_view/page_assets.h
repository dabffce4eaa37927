// The page hso-view serves (page/: HTML, JavaScript, CSS), compiled into the binary by
// embed_page.cmake, so the tool works offline and from any directory.
#pragma once

#include <cstddef>
#include <string>

namespace hso_view {

struct PageAsset {
    const char *path;  // "/", "/viewer.js", ...
    const char *mime;
    const unsigned char *data;
    size_t size;
};

// The asset served at `path`, or nullptr.
const PageAsset *find_page_asset(const std::string &path);

}  // namespace hso_view
