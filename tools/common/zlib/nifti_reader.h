// NIfTI-1 volumes: .nii (header and data in one file), .nii.gz (the same, gzip-compressed) and
// the .hdr/.img pair. 3D scalar data of the integer and float types; scl_slope/scl_inter are
// applied when the scaled values are whole numbers that fit 16 bits (CT stored with an
// intercept of -1024 becomes int16 Hounsfield units) and reported otherwise. The qform/sform
// orientation is not applied; pixdim gives the spacing.
#pragma once

#include <string>

#include "common/core/volume.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

// True if the file (or its gzip-decoded start) begins with a NIfTI-1 header size (348).
bool has_nifti_header(const std::string &path);

// The header and where the payload lies, without reading the payload (volume_box.cpp reads
// a part of it). Throws ToolError as the load function below does for the header.
VolumeLayout nifti_layout(const std::string &path, const VolumeOverrides &overrides);

// Throws ToolError for a malformed or unsupported header or payload.
VolumeFile load_nifti(const std::string &path, const VolumeOverrides &overrides,
                      void (*progress)(double, void *), void *user);

}  // namespace hso_tools
