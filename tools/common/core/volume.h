// A volume as the tools hold it (VolumeFile: voxels, dims, spacing, orientation, notes), what the
// command line may say about it (VolumeOverrides), and the small parsers of voxel types and
// `NAME_XxYxZ_TYPE.raw[.gz]` names. Reading one from disk is zlib/volume_file.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/orientation.h"
#include "hso/hso.h"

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

// A box of voxels, for brick reads (zlib/volume_file.h, load_volume_box) and brick layouts.
struct VoxelBox { uint32_t first[3]; uint32_t end[3]; };  // voxels first .. end - 1 per axis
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

}  // namespace hso_tools
