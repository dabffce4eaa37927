// Volumes from stacks of 2D slices (TIFF or PNG, 8- or 16-bit greyscale) read with
// OpenImageIO: slice k of the list (see slice_list.h) is z = k, image row 0 is y = 0. The
// spacing is 1 unless --spacing says otherwise (image resolution tags are not trusted).
#pragma once

#include <string>

#include "common/zlib/volume_file.h"

namespace hso_tools {

// Throws ToolError for missing, unreadable or inconsistent slices.
VolumeFile load_slice_stack(const std::string &path, const VolumeOverrides &overrides,
                            void (*progress)(double, void *), void *user);

// Lets load_volume() read slice stacks. The reader lives with the OpenImageIO code, which the
// file-format library must not depend on, so each tool that links it switches it on.
void enable_slice_stacks();

}  // namespace hso_tools
