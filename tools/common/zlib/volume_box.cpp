// BoxSource (box_source.h), and load_volume_box and read_volume_info (volume_file.h) on it: the
// header readers' layouts, the rule that refuses value-dependent conversions, and payload_box
// for the voxels.
#include <algorithm>
#include <cstring>

#include "common/core/tool_error.h"
#include "common/zlib/box_source.h"
#include "common/zlib/metaimage_reader.h"
#include "common/zlib/nifti_reader.h"
#include "common/zlib/nrrd_reader.h"
#include "common/zlib/payload_detail.h"
#include "common/zlib/raw_layout.h"
#include "common/zlib/volume_formats.h"

namespace hso_tools {

namespace {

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

VolumeLayout header_layout(const std::string &path, const std::string &format, const VolumeOverrides &o) {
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
    return layout;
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

BoxSource::BoxSource(const std::string &path, const VolumeOverrides &o) : max_voxels_(o.max_voxels) {
    const std::string format = detect_volume_format(path);
    if (!o.series.empty() && format != "dicom")  // as load_volume says
        throw UsageError(path + ": --series is for DICOM series, and this is not DICOM");
    if (format.empty()) {
        info_ = raw_layout(path, o, &region_);
    } else {
        const VolumeLayout layout = header_layout(path, format, o);
        has_header_ = true;
        header_bytes_ = layout.header_bytes;
        header_ = layout.header;
        region_ = layout.region;
        info_ = header_.describe(path, o);
        info_.type = header_decided_type(path, header_);
    }
    box_notes_ = info_.notes;
    // The payload's fit in its file, as a box read checks it; what follows a compressed payload
    // is not known without decoding it all.
    const uint64_t size = open_regular_file(region_.path).size;
    if (compressed()) {
        check_deflated_claim(region_, size, payload_bytes());
    } else {
        PayloadTail tail;
        stored_payload_start(region_, size, payload_bytes(), &tail);
        note_tail(region_, tail, &info_);
    }
}

uint64_t BoxSource::sample_bytes() const {
    return has_header_ ? hso_tools::sample_bytes(header_.sample) : info_.voxel_bytes();
}

void BoxSource::to_host_order(unsigned char *bytes, uint64_t n) const {
    const uint64_t size = sample_bytes();
    if (has_header_ && size > 1 && header_.big_endian != host_is_big_endian())
        for (uint64_t i = 0; i + size <= n; i += size) std::reverse(bytes + i, bytes + i + size);
    // As the whole read of a header format stores float32 (through a double, sample_type.cpp,
    // which quiets a signalling NaN; raw files keep their bits), so that a box holds the very
    // bits load_volume holds.
    if (has_header_ && info_.type == HSO_VOXEL_FLOAT32)
        for (uint64_t i = 0; i + 4 <= n; i += 4) {
            uint32_t bits;
            std::memcpy(&bits, bytes + i, 4);
            if ((bits & 0x7f800000u) == 0x7f800000u && (bits & 0x007fffffu)) bits |= 0x00400000u;
            std::memcpy(bytes + i, &bits, 4);
        }
}

VolumeFile BoxSource::read(const VoxelBox &box, BoxReadStats *stats, bool pages, void (*progress)(double, void *),
                           void *user) const {
    const std::string &path = info_.path;
    check_box(path, box, info_.dims);
    // The box as a volume of its own: what the whole read gives, without value conversions
    // (header_decided_type accepts only types stored as the engine holds them, unscaled, whose
    // conversion adds no notes), the storage filled in place.
    VolumeFile v = info_;
    v.notes = box_notes_;
    for (int a = 0; a < 3; ++a) {
        v.dims[a] = box.end[a] - box.first[a];
        v.global_dims[a] = info_.dims[a];
        v.box_first[a] = box.first[a];
    }
    VolumeOverrides cap;
    cap.max_voxels = max_voxels_;
    check_voxel_claim(path, v.dims, cap);  // what this read holds: the box
    const uint64_t bytes = v.voxel_count() * sample_bytes();
    check_volume_bytes(region_.path, bytes);
    v.storage.assign(size_t((bytes + 1) / 2), 0);
    unsigned char *out = reinterpret_cast<unsigned char *>(v.storage.data());
    PayloadTail tail;
    BoxReadStats ignored;
    read_payload_box(region_, info_.dims, sample_bytes(), box, out, pages, progress, user, &tail, stats ? stats : &ignored);
    if (stats) stats->header_bytes = header_bytes_;
    to_host_order(out, bytes);
    note_tail(region_, tail, &v);
    return v;
}

void BoxSource::decode_all(const PayloadSink &sink, BoxReadStats *stats) {
    if (!compressed()) throw ToolError(info_.path + ": internal error: decode_all on a stored payload");
    PayloadTail tail;
    BoxReadStats ignored;
    inflate_payload(region_, payload_bytes(), payload_bytes(), sink, nullptr, nullptr, &tail, stats ? stats : &ignored);
    note_tail(region_, tail, &info_);
}

void BoxSource::read_from_copy(const std::string &path) {
    PayloadRegion copy;
    copy.path = path;
    copy.exact = true;
    region_ = copy;
}

VolumeFile read_volume_info(const std::string &path, const VolumeOverrides &overrides) {
    return BoxSource(path, overrides).info();
}

VolumeFile load_volume_box(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                           void (*progress)(double, void *), void *user) {
    return load_volume_box_counted(path, overrides, box, nullptr, progress, user);
}

VolumeFile load_volume_box_counted(const std::string &path, const VolumeOverrides &overrides, const VoxelBox &box,
                                   BoxReadStats *stats, void (*progress)(double, void *), void *user) {
    return BoxSource(path, overrides).read(box, stats, false, progress, user);
}

}  // namespace hso_tools
