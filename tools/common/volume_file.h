// Reading volumes from disk: headerless raw voxels, plain or gzip-compressed, with dims and type
// from a `NAME_XxYxZ_TYPE.raw[.gz]` file name (the ../shared/data convention) or from options.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"
#include "orientation.h"

namespace hso_tools {

struct VolumeFile {
    std::string path;
    std::string name;              // dataset name: the part of the file name before the dims
    hso_voxel_type type = HSO_VOXEL_UINT8;
    uint32_t dims[3] = {0, 0, 0};
    float spacing[3] = {1, 1, 1};
    std::vector<uint16_t> storage; // voxels (vector storage is 16-byte aligned: fine for float32)
    std::string format = "raw";    // which reader: raw, nrrd, metaimage, nifti, slices, dicom
    std::vector<std::string> notes; // what the reader changed or ignored (scaling, spacing...)
    Orientation orientation;       // where the file puts the volume in patient LPS (identity if nowhere)
    uint32_t global_dims[3] = {0, 0, 0}; // a box read: the whole file's dims (0 = this is the whole volume)
    uint32_t box_first[3] = {0, 0, 0};   // a box read: the file index of this box's voxel (0, 0, 0)

    const void *voxels() const { return storage.data(); }
    size_t voxel_bytes() const { return type == HSO_VOXEL_UINT8 ? 1 : (type == HSO_VOXEL_FLOAT32 ? 4 : 2); }
    uint64_t voxel_count() const { return uint64_t(dims[0]) * dims[1] * dims[2]; }
};

// The most voxels a reader takes unless --max-voxels says otherwise: 2^32 (2048 x 2048 x 1024,
// 8 GiB at 16 bits). A header or name is a few bytes that can claim 65535^3; the claim is
// refused before anything is allocated or decoded, whatever the machine's memory.
constexpr uint64_t kDefaultMaxVoxels = uint64_t(1) << 32;

// What the command line says about a volume; unset fields come from the file name.
struct VolumeOverrides {
    bool has_dims = false, has_type = false, has_spacing = false;
    uint32_t dims[3] = {0, 0, 0};
    hso_voxel_type type = HSO_VOXEL_UINT8;
    float spacing[3] = {1, 1, 1};
    std::string series;  // DICOM: which series (its SeriesInstanceUID or 1-based number), "" = the only one
    uint64_t max_voxels = kDefaultMaxVoxels;  // --max-voxels: the cap on what a read holds (a box read: the box)
};

// Throws ToolError naming path when dims claim more than overrides.max_voxels voxels. Every
// reader calls it as soon as it knows the dims, before reading or allocating voxels.
void check_voxel_claim(const std::string &path, const uint32_t dims[3], const VolumeOverrides &overrides);

// Parses "uint8" / "uint16" / "int16" / "float32" (throws UsageError otherwise).
hso_voxel_type parse_voxel_type(const std::string &text);
const char *voxel_type_name(hso_voxel_type type);

// Splits a file name of the form NAME_XxYxZ_TYPE.raw[.gz]. Returns false if it has no such form.
bool parse_volume_name(const std::string &path, std::string *name, uint32_t dims[3],
                       hso_voxel_type *type);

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
struct VoxelBox { uint32_t first[3]; uint32_t end[3]; };  // voxels first .. end - 1 per axis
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

// What a box read read, so tests and logs can check that it read no more than the box needs.
struct BoxReadStats {
    uint64_t header_bytes = 0;      // header: bytes read to parse it (NIfTI: 348; NRRD, MetaImage:
                                    // the header in 4 KiB, 8 KiB... pieces until it ends)
    uint64_t stored_bytes = 0;      // stored payload: bytes read (exactly the box's x-runs, and the
                                    // gaps below when whole pages are read)
    uint64_t stored_reads = 0;      // stored payload: seek-and-read calls (x-runs that touch are one)
    uint64_t gap_bytes = 0;         // stored payload, whole-page reads (BoxSource::read): bytes read
                                    // between runs less than a page apart, and dropped
    uint64_t decoded_bytes = 0;     // compressed payload: bytes decompressed (= skipped bytes + the
                                    // payload offset just past the box's last byte)
    uint64_t compressed_bytes = 0;  // compressed payload: bytes read from the file
};
// load_volume_box that also reports what it read (`stats` may be null).
VolumeFile load_volume_box_counted(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                                   BoxReadStats *stats, void (*progress)(double, void *) = nullptr,
                                   void *user = nullptr);

}  // namespace hso_tools
