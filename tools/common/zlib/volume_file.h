// Reading volumes from disk: headerless raw voxels, plain or gzip-compressed, with dims and type
// from a `NAME_XxYxZ_TYPE.raw[.gz]` file name (the ../shared/data convention) or from options;
// NRRD, MetaImage, NIfTI-1 and (through the formats registered) slice stacks and DICOM.
#pragma once

#include <cstdint>
#include <string>

#include "common/core/volume.h"

namespace hso_tools {

// Loads a volume: NRRD, MetaImage, NIfTI-1 or a slice stack (see formats/volume_formats.h)
// when the path is one, otherwise a raw volume. Throws ToolError with a clear message for a missing, unreadable,
// corrupt, truncated or oversized file, or one whose size does not match the dims.
// `progress` (may be null) is called with the fraction read so far.
VolumeFile load_volume(const std::string &path, const VolumeOverrides &overrides,
                       void (*progress)(double fraction, void *user) = nullptr,
                       void *user = nullptr);

// Box reads, for sort-last MPI rendering: each rank loads only its brick of a large file.
//
// Accepted: raw (.raw, .raw.gz, any headerless file load_volume reads as raw), NRRD with raw or
// gzip encoding (.nrrd, .nhdr), NIfTI-1 (.nii, .nii.gz, .hdr/.img) and MetaImage (.mha, .mhd,
// plain or compressed). Refused with a ToolError: DICOM, slice stacks and NRRD text encoding.
//
// The rule that keeps every rank's box equal to the whole read: load_volume picks the engine
// type of int8/int32/uint32 data, and whether scl_slope/scl_inter apply, from the values, and
// refuses float64 data when some value leaves float32's range; a box sees only some values and
// could decide otherwise. So a header format's box read accepts only samples stored as uint8,
// uint16, int16 or float32 (either byte order) with no value scaling, whose engine type the
// header alone decides, and refuses every other type with a ToolError ("convert the file
// first"). Raw files are always one of those four types.
//
// Checks: every size and header check load_volume makes, the payload's fit in the file among
// them, is made on the whole file; the memory cap (check_volume_bytes) applies to the box,
// since holding less than the whole volume is the point. A compressed payload is decoded only
// up to the box's last byte, so damage or extra data after it is found only by the box that
// holds the payload's last byte: that box makes load_volume's end checks (and notes).
// What load_volume would return, without the voxels (storage empty): name, format, type, dims, spacing,
// orientation, notes. Reads only the header (a raw file: its name and size). Throws the
// refusals load_volume_box would (so the type it gives is the one every box read gives), and
// checks the payload against the data file's size as a box read does; it notes data after a
// stored payload, but cannot know what follows a compressed one (that note is missing).
VolumeFile read_volume_info(const std::string &path, const VolumeOverrides &overrides);
// Only the voxels in `box` of the volume at path: dims = box size, global_dims = the file's dims,
// box_first = box.first, everything else as load_volume gives it; the voxels are exactly those
// load_volume would hold at those indices. Reads no stored voxel outside the box's rows and
// decompresses a compressed file only up to the box's last byte. Raw (.raw, .raw.gz), NRRD
// (raw and gzip encodings; .nrrd and .nhdr), NIfTI-1 (.nii, .nii.gz, .hdr/.img) and MetaImage;
// anything else (DICOM, slice stacks, NRRD text encoding...) gets a ToolError saying box reads are not supported for it.
// The orientation is the file's: its origin is file voxel (0, 0, 0), not box voxel (0, 0, 0).
// A box outside the volume or empty on some axis is a ToolError.
VolumeFile load_volume_box(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                           void (*progress)(double, void *) = nullptr, void *user = nullptr);

// load_volume_box that also reports what it read (`stats` may be null).
VolumeFile load_volume_box_counted(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                                   BoxReadStats *stats, void (*progress)(double, void *) = nullptr,
                                   void *user = nullptr);

}  // namespace hso_tools
