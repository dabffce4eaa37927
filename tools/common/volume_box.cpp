// load_volume_box and read_volume_info (volume_file.h): the header readers' layouts, the rule
// that refuses value-dependent conversions, and payload_box for the voxels.
#include <cstring>

#include "formats/payload_detail.h"
#include "formats/metaimage_reader.h"
#include "formats/nifti_reader.h"
#include "formats/nrrd_reader.h"
#include "formats/payload_box.h"
#include "formats/raw_layout.h"
#include "formats/volume_formats.h"
#include "tool_error.h"
#include "volume_file.h"

namespace hso_tools {

namespace {

// A file a box read accepts: what load_volume would give without voxels, and where they lie.
struct BoxSource {
    VolumeFile info;
    PayloadRegion region;
    bool has_header = false;
    uint64_t header_bytes = 0;
    VolumeHeader header;  // has_header: the samples as the file stores them
    uint64_t sample_bytes() const { return has_header ? hso_tools::sample_bytes(header.sample) : info.voxel_bytes(); }
};

// The engine type every box of this header's data gets, or a ToolError when load_volume would
// decide it, or the values, from the values themselves (see volume_file.h).
hso_voxel_type header_decided_type(const std::string &path, const VolumeHeader &h) {
    const bool scaled = !h.map.identity();
    switch (h.sample) {
        case SampleType::UInt8: if (!scaled) return HSO_VOXEL_UINT8; break;
        case SampleType::UInt16: if (!scaled) return HSO_VOXEL_UINT16; break;
        case SampleType::Int16: if (!scaled) return HSO_VOXEL_INT16; break;
        case SampleType::Float32: if (!scaled) return HSO_VOXEL_FLOAT32; break;
        default: break;
    }
    throw ToolError(path + ": box reads need voxels stored as uint8/uint16/int16/float32 without value scaling; this " +
                    h.format + " file stores " + sample_type_name(h.sample) + (scaled ? " with value scaling" : "") +
                    ", which the whole-file read converts depending on the values; convert the file first");
}

BoxSource open_box_source(const std::string &path, const VolumeOverrides &o) {
    const std::string format = detect_volume_format(path);
    if (!o.series.empty() && format != "dicom")  // as load_volume says
        throw UsageError(path + ": --series is for DICOM series, and this is not DICOM");
    BoxSource s;
    if (format.empty()) {
        s.info = raw_layout(path, o, &s.region);
        return s;
    }
    VolumeLayout layout;
    if (format == "nrrd") layout = nrrd_layout(path, o);
    else if (format == "metaimage") layout = metaimage_layout(path, o);
    else if (format == "nifti") layout = nifti_layout(path, o);
    else
        throw ToolError(path + ": box reads are not supported for " +
                        (format == "dicom" ? std::string("DICOM series") : std::string("slice stacks")) +
                        "; convert it to NRRD, NIfTI-1, MetaImage or raw first");
    if (layout.text)
        throw ToolError(path + ": box reads are not supported for NRRD text encoding (the samples cannot be found "
                        "without reading all before them); convert it to raw or gzip encoding first");
    s.has_header = true;
    s.header_bytes = layout.header_bytes;
    s.header = layout.header;
    s.region = layout.region;
    s.info = s.header.describe(path, o);
    s.info.type = header_decided_type(path, s.header);
    return s;
}

void check_box(const std::string &path, const VoxelBox &box, const uint32_t dims[3]) {
    for (int a = 0; a < 3; ++a)
        if (box.first[a] >= box.end[a] || box.end[a] > dims[a])
            throw ToolError(path + ": box " + std::to_string(box.first[0]) + ".." + std::to_string(box.end[0]) + " x " +
                            std::to_string(box.first[1]) + ".." + std::to_string(box.end[1]) + " x " +
                            std::to_string(box.first[2]) + ".." + std::to_string(box.end[2]) +
                            " is empty or not inside the volume's " + std::to_string(dims[0]) + "x" +
                            std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " voxels (axis " +
                            std::to_string(a) + ")");
}

}  // namespace

VolumeFile read_volume_info(const std::string &path, const VolumeOverrides &overrides) {
    BoxSource s = open_box_source(path, overrides);
    // The payload's fit in its file, as a box read checks it; what follows a compressed payload
    // is not known without decoding it all.
    const uint64_t bytes = s.info.voxel_count() * s.sample_bytes();
    const uint64_t size = open_regular_file(s.region.path).size;
    if (s.region.compression == Compression::Deflate) {
        check_deflated_claim(s.region, size, bytes);
    } else {
        PayloadTail tail;
        stored_payload_start(s.region, size, bytes, &tail);
        note_tail(s.region, tail, &s.info);
    }
    return s.info;
}

VolumeFile load_volume_box(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                           void (*progress)(double, void *), void *user) {
    return load_volume_box_counted(path, overrides, box, nullptr, progress, user);
}

VolumeFile load_volume_box_counted(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                                   BoxReadStats *stats, void (*progress)(double, void *), void *user) {
    const BoxSource s = open_box_source(path, overrides);
    check_box(path, box, s.info.dims);
    uint32_t box_dims[3];
    for (int a = 0; a < 3; ++a) box_dims[a] = box.end[a] - box.first[a];
    check_voxel_claim(path, box_dims, overrides);  // what this read holds: the box
    const uint64_t sample = s.sample_bytes();
    PayloadTail tail;
    const std::vector<unsigned char> bytes =
        read_payload_box(s.region, s.info.dims, sample, box, progress, user, &tail, stats);
    if (stats) stats->header_bytes = s.header_bytes;
    VolumeFile v;
    if (s.has_header) {
        // The box as a volume of its own: finish() decodes its byte order, and with the types
        // accepted here it picks the type header_decided_type gave and adds no notes of its own.
        VolumeHeader part = s.header;
        for (int a = 0; a < 3; ++a) part.dims[a] = box.end[a] - box.first[a];
        v = part.finish(path, bytes, overrides);
        if (v.type != s.info.type)
            throw ToolError(path + ": internal error: the box read's type differs from the whole read's");
        note_tail(s.region, tail, &v);
    } else {
        v = s.info;
        for (int a = 0; a < 3; ++a) v.dims[a] = box.end[a] - box.first[a];
        v.storage.resize(size_t((bytes.size() + 1) / 2));
        if (!bytes.empty()) std::memcpy(v.storage.data(), bytes.data(), bytes.size());
    }
    for (int a = 0; a < 3; ++a) {
        v.global_dims[a] = s.info.dims[a];
        v.box_first[a] = box.first[a];
    }
    return v;
}

}  // namespace hso_tools
