#include "common/zlib/volume_file.h"

#include <cerrno>
#include <cstring>

#include "common/core/datasets.h"
#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/raw_layout.h"
#include "common/zlib/volume_formats.h"

namespace hso_tools {

VolumeFile raw_layout(const std::string &path, const VolumeOverrides &o, PayloadRegion *region) {
    VolumeFile v;
    v.path = path;
    std::string name;
    uint32_t dims[3];
    hso_voxel_type type;
    const bool named = parse_volume_name(path, &name, dims, &type);
    v.name = named ? name : file_name_of(path);
    if (o.has_dims) std::memcpy(v.dims, o.dims, sizeof dims);
    else if (named) std::memcpy(v.dims, dims, sizeof dims);
    else throw UsageError(path + ": the file name does not give NAME_XxYxZ_TYPE; pass --dims X Y Z and --type");
    v.type = o.has_type ? o.type : (named ? type : HSO_VOXEL_UINT8);
    if (!o.has_type && !named)
        throw UsageError(path + ": pass --type uint8|uint16|int16 (the file name does not say)");
    for (int a = 0; a < 3; ++a)
        if (v.dims[a] < 1 || v.dims[a] > HSO_MAX_DIM)
            throw ToolError(path + ": dimension " + std::to_string(v.dims[a]) + " is outside 1.." +
                            std::to_string(HSO_MAX_DIM));
    const DatasetInfo *known = find_dataset(v.name);
    for (int a = 0; a < 3; ++a)
        v.spacing[a] = o.has_spacing ? o.spacing[a] : (known ? known->spacing[a] : 1.0f);

    // The claim of the name is checked against the file before anything is allocated (a
    // 10-byte file named 65535x65535x65535 must not cost 512 GiB first): stored data by the
    // file's size, gzip data (in read_payload) by what deflate can hold, and then the buffer
    // grows only as data arrives. Either way the voxels must be the whole file.
    // The name alone says whether the data are compressed (.gz): raw voxels may begin with any
    // bytes, the gzip magic 1f 8b included, so sniffing would misread some valid volumes.
    *region = PayloadRegion{};
    region->path = path;
    region->exact = true;
    if (ends_with_ci(path, ".gz")) {
        region->compression = Compression::Deflate;
        return v;
    }
    // A mismatch is reported before the voxels are read (the read checks the size again, on
    // its own descriptor).
    const uint64_t expected = v.voxel_count() * v.voxel_bytes();
    const std::string needs = std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" +
                              std::to_string(v.dims[2]) + " " + voxel_type_name(v.type) + " needs " +
                              std::to_string(expected);
    const uint64_t size = open_regular_file(path).size;
    // Sniffed only for the message: a box read must not read voxels outside its box.
    const char *hint =
        size != expected && starts_with_gzip_magic(path) ? "; it starts like gzip data: name it .gz to read it so" : "";
    if (size < expected)
        throw ToolError(path + ": holds " + std::to_string(size) + " bytes of voxels but " + needs +
                        " (truncated, or wrong dims/type" + hint + ")");
    if (size > expected)
        throw ToolError(path + ": holds more than the " + std::to_string(expected) +
                        " bytes its dims and type need (wrong dims/type?" + hint + ")");
    return v;
}

VolumeFile load_volume(const std::string &path, const VolumeOverrides &o,
                       void (*progress)(double, void *), void *user) {
    VolumeFile v;
    // --series picks among DICOM series; anywhere else it would be ignored without a word.
    if (!o.series.empty() && detect_volume_format(path) != "dicom")
        throw UsageError(path + ": --series is for DICOM series, and this is not DICOM");
    if (load_formatted_volume(path, o, progress, user, &v)) return v;
    PayloadRegion region;
    v = raw_layout(path, o, &region);
    const uint64_t expected = v.voxel_count() * v.voxel_bytes();
    check_payload_claim(region, expected);
    check_voxel_claim(path, v.dims, o);
    const std::vector<unsigned char> bytes = read_payload(region, expected, progress, user);
    v.storage.resize(size_t((expected + 1) / 2));
    std::memcpy(v.storage.data(), bytes.data(), bytes.size());
    return v;
}

}  // namespace hso_tools
