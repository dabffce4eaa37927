// NRRD volumes (.nrrd with the header attached, .nhdr with the data in a separate file):
// scalar 2D/3D arrays with raw, gzip or text encoding, either byte order, spacing from
// "spacings" or "space directions", "byte skip" and "line skip". Orientation (space
// directions beyond their lengths, space origin) is not applied.
#pragma once

#include <string>

#include "common/core/volume.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

// True if the file starts with the NRRD magic ("NRRD000").
bool has_nrrd_magic(const std::string &path);

// The header and where the payload lies, without reading the payload (volume_box.cpp reads
// a part of it). Throws ToolError as the load function below does for the header.
VolumeLayout nrrd_layout(const std::string &path, const VolumeOverrides &overrides);

// Throws ToolError for a malformed or unsupported header or payload.
VolumeFile load_nrrd(const std::string &path, const VolumeOverrides &overrides,
                     void (*progress)(double, void *), void *user);

}  // namespace hso_tools
