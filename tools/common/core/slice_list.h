// Which files make up a stack of 2D slices: every TIFF/PNG file in a directory in natural
// order (slice2 before slice10), or the files a printf pattern such as "ct/slice_%03d.png"
// names, counting up from 0 (or 1) until the first missing number. No image is read here.
#pragma once

#include <string>
#include <vector>

namespace hso_tools {

// True if path is a directory, ends in '/', or holds a '%' and names nothing (a %d pattern).
bool is_slice_stack_path(const std::string &path);

// The pattern with `index` filled in. Throws ToolError for a pattern with no conversion, more
// than one, or another conversion than d ("%%" stands for a literal %).
std::string expand_slice_pattern(const std::string &pattern, long index);

// The slice files in order (throws ToolError if there are none, more than HSO_MAX_DIM, or one
// that is not a regular file, and for a path ending in '/' that is not a directory).
std::vector<std::string> list_slices(const std::string &path);

}  // namespace hso_tools
