// MetaImage volumes (ITK's MetaIO): .mha with the data after the header, .mhd with the data
// in the file ElementDataFile names. Scalar 2D/3D images, either byte order, optionally
// zlib-compressed (CompressedData = True), spacing from ElementSpacing (or ElementSize).
#pragma once

#include <string>

#include "common/core/volume.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

// The header and where the payload lies, without reading the payload (volume_box.cpp reads
// a part of it). Throws ToolError as the load function below does for the header.
VolumeLayout metaimage_layout(const std::string &path, const VolumeOverrides &overrides);

// Throws ToolError for a malformed or unsupported header or payload.
VolumeFile load_metaimage(const std::string &path, const VolumeOverrides &overrides,
                          void (*progress)(double, void *), void *user);

}  // namespace hso_tools
