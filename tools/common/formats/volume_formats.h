// Which reader a volume path needs: by extension (.nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz/.hdr),
// then by content (the NRRD magic, a NIfTI-1 header) for files whose name says nothing, and a
// directory or %d pattern for slice stacks. load_volume() asks here first and reads the file
// as headerless raw voxels only when no format claims it.
#pragma once

#include <string>

#include "../volume_file.h"

namespace hso_tools {

using SliceStackLoader = VolumeFile (*)(const std::string &path, const VolumeOverrides &overrides,
                                        void (*progress)(double, void *), void *user);
// Registered by enable_slice_stacks() (the OpenImageIO side); null turns stacks off again.
void set_slice_stack_loader(SliceStackLoader loader);

// The format name that would read path ("nrrd", "metaimage", "nifti", "slices"), or "" for
// headerless raw.
std::string detect_volume_format(const std::string &path);

// Loads path if some format claims it; returns false for headerless raw files. Throws
// ToolError for a claimed file that is malformed, or a slice stack without the reader.
bool load_formatted_volume(const std::string &path, const VolumeOverrides &overrides,
                           void (*progress)(double, void *), void *user, VolumeFile *out);

}  // namespace hso_tools
