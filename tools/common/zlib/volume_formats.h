// Which reader a volume path needs: by extension (.nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz/.hdr),
// then by content (the NRRD magic, a NIfTI-1 header) for files whose name says nothing, and a
// directory or %d pattern for slice stacks. load_volume() asks here first and reads the file
// as headerless raw voxels only when no format claims it.
#pragma once

#include <string>

#include "common/zlib/volume_file.h"

namespace hso_tools {

using SliceStackLoader = VolumeFile (*)(const std::string &path, const VolumeOverrides &overrides,
                                        void (*progress)(double, void *), void *user);
// Registered by enable_slice_stacks() (the OpenImageIO side); null turns stacks off again.
void set_slice_stack_loader(SliceStackLoader loader);

// Registered by enable_dicom() (the GDCM side, dicom_reader.h); null when the build has none.
void set_dicom_loader(SliceStackLoader loader);
bool have_dicom_loader();
// What DICOM input is told when there is no DICOM reader.
extern const char *const kNoDicomReader;

// True if the file is a regular file with "DICM" at offset 128 (the DICOM Part 10 preamble).
bool has_dicom_magic(const std::string &path);
// True if path is a directory holding a .dcm file or a file with the DICOM magic, in it or in
// its subdirectories (walk_directory).
bool directory_has_dicom(const std::string &path);

// The format name that would read path ("nrrd", "metaimage", "nifti", "dicom", "slices"), or ""
// for headerless raw. A directory with DICOM files in it, a .dcm file or a file with the DICOM
// magic is "dicom".
std::string detect_volume_format(const std::string &path);

// Loads path if some format claims it; returns false for headerless raw files. Throws
// ToolError for a claimed file that is malformed, or a slice stack without the reader.
bool load_formatted_volume(const std::string &path, const VolumeOverrides &overrides,
                           void (*progress)(double, void *), void *user, VolumeFile *out);

}  // namespace hso_tools
