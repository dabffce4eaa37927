// What a volume file's header says (sample type, byte order, dims, spacing, value scaling),
// shared by the NRRD, MetaImage and NIfTI readers, and the one place that turns a header plus
// its payload into a VolumeFile: overrides, spacing checks and the exact type conversion.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/sample_type.h"
#include "common/core/volume.h"
#include "common/zlib/payload_reader.h"

namespace hso_tools {

struct VolumeHeader {
    std::string format;                 // "nrrd", "metaimage", "nifti"
    SampleType sample = SampleType::UInt8;
    bool big_endian = false;
    uint32_t dims[3] = {1, 1, 1};
    float spacing[3] = {1, 1, 1};
    LinearMap map;                      // applied when every mapped value is exact, else reported
    std::vector<std::string> notes;

    // Records a header spacing: finite and > 0 is kept (a negative one is a flip: its size is
    // kept), anything else stays 1 with a note.
    void set_spacing(int axis, double value);
    Orientation orientation;
    // Records the header's index-to-world map in patient LPS (axes[a]: where index axis a
    // points, any length; origin: voxel 0), made orthonormal (make_orientation); `source` names
    // the header field.
    void set_orientation(const double axes[3][3], const double origin[3], const char *source);
    uint64_t voxel_count() const { return uint64_t(dims[0]) * dims[1] * dims[2]; }
    uint64_t payload_bytes() const { return voxel_count() * sample_bytes(sample); }

    // --dims and --type describe headerless files; with a header they are a mistake.
    void check_overrides(const std::string &path, const VolumeOverrides &overrides) const;
    // The VolumeFile without voxels: name, format, notes, orientation, dims, spacing (type unset).
    VolumeFile describe(const std::string &path, const VolumeOverrides &overrides) const;
    // Converts the payload (payload_bytes() long) into the engine's types. Throws ToolError if
    // the values cannot be held exactly.
    VolumeFile finish(const std::string &path, const std::vector<unsigned char> &payload,
                      const VolumeOverrides &overrides) const;
    // Reads the payload from `region` and finishes; data after the voxels gets a note.
    VolumeFile load(const std::string &path, const PayloadRegion &region, const VolumeOverrides &overrides,
                    void (*progress)(double, void *), void *user) const;
};

// What load() notes about data after the voxels (nothing if there is none).
void note_tail(const PayloadRegion &region, const PayloadTail &tail, VolumeFile *v);

// A header format's file before its voxels are read: the header and where its payload lies.
struct VolumeLayout {
    VolumeHeader header;
    PayloadRegion region;
    bool text = false;  // NRRD text encoding: the samples are decimal numbers, not bytes
    uint64_t header_bytes = 0;  // bytes read from the header's file to parse it
};

// The file name without its directory and without a volume extension (.nrrd, .nii.gz, ...).
std::string volume_stem(const std::string &path);

}  // namespace hso_tools
