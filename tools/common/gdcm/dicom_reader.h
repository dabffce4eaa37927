// DICOM series read with GDCM (the library ITK, VTK and 3D Slicer use): a directory of slice
// files, or one file (a multi-frame object, or a single slice). Files are grouped by
// SeriesInstanceUID, slices sorted by ImagePositionPatient projected on the slice normal
// (row x column direction cosines), the slice spacing comes from those positions, the in-plane
// spacing from PixelSpacing, and RescaleSlope/Intercept is applied (CT becomes int16 HU). The
// volume is in stored index order: x = columns, y = rows, z = slices along the normal; the
// orientation and origin are reported in a note, not applied. docs/FORMATS.md lists what is
// refused and why. Built only when GDCM is found (libgdcm-dev). GDCM runs in a helper process,
// hso-dicom-reader (dicom_child.h).
#pragma once

#include <string>

#include "common/zlib/volume_file.h"

namespace hso_tools {

// Throws ToolError naming the problem and the file(s) for anything it cannot read exactly.
VolumeFile load_dicom(const std::string &path, const VolumeOverrides &overrides,
                      void (*progress)(double, void *), void *user);

// load_dicom() runs this in hso-dicom-reader (dicom_child.h); it is GDCM in this process,
// whose assertions abort the program on some damaged files. Only hso-dicom-reader calls it.
VolumeFile load_dicom_in_process(const std::string &path, const VolumeOverrides &overrides,
                                 void (*progress)(double, void *), void *user);

// Lets load_volume() read DICOM (the GDCM side, which the file-format library must not depend
// on): each tool linking hso_tools_dicom switches it on.
void enable_dicom();

}  // namespace hso_tools
