// A headerless raw file before its voxels are read (defined in volume_file.cpp beside
// load_volume, which reads it whole; volume_box.cpp reads a box of it).
#pragma once

#include <string>

#include "common/core/volume.h"
#include "common/zlib/payload_reader.h"

namespace hso_tools {

// The VolumeFile load_volume gives, without voxels, and where they lie (the whole file, which
// they must fill exactly). Throws as load_volume does for a name or options that say too
// little, dims out of range, and a stored file whose size does not match the dims and type.
VolumeFile raw_layout(const std::string &path, const VolumeOverrides &overrides, PayloadRegion *region);

}  // namespace hso_tools
