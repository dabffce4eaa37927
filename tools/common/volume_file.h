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

struct VoxelBox { uint32_t first[3]; uint32_t end[3]; };  // voxels first .. end - 1 per axis

// What the command line says about a volume; unset fields come from the file name.
struct VolumeOverrides {
    bool has_dims = false, has_type = false, has_spacing = false;
    uint32_t dims[3] = {0, 0, 0};
    hso_voxel_type type = HSO_VOXEL_UINT8;
    float spacing[3] = {1, 1, 1};
    std::string series;  // DICOM: which series (its SeriesInstanceUID or 1-based number), "" = the only one
};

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

}  // namespace hso_tools
