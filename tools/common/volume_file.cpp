#include "volume_file.h"

#include <cerrno>
#include <cstring>

#include "datasets.h"
#include "formats/header_text.h"
#include "formats/payload_reader.h"
#include "formats/raw_layout.h"
#include "formats/volume_formats.h"
#include "regular_file.h"
#include "tool_error.h"

namespace hso_tools {

hso_voxel_type parse_voxel_type(const std::string &text) {
    if (text == "uint8") return HSO_VOXEL_UINT8;
    if (text == "uint16") return HSO_VOXEL_UINT16;
    if (text == "int16") return HSO_VOXEL_INT16;
    if (text == "float32") return HSO_VOXEL_FLOAT32;
    throw UsageError("unknown voxel type '" + text + "' (uint8, uint16, int16 or float32)");
}

const char *voxel_type_name(hso_voxel_type type) {
    switch (type) {
        case HSO_VOXEL_UINT16: return "uint16";
        case HSO_VOXEL_INT16: return "int16";
        case HSO_VOXEL_FLOAT32: return "float32";
        default: return "uint8";
    }
}

static std::string base_name(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

static bool parse_dim(const std::string &text, uint32_t *out) {
    if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = uint32_t(std::stoul(text));
    return true;
}

bool parse_volume_name(const std::string &path, std::string *name, uint32_t dims[3],
                       hso_voxel_type *type) {
    // NAME_XxYxZ_TYPE.raw[.gz]: peel the suffixes off the end, so NAME may hold underscores.
    std::string file = base_name(path);
    for (const char *suffix : {".gz", ".raw"}) {
        const size_t n = std::strlen(suffix);
        if (file.size() > n && file.compare(file.size() - n, n, suffix) == 0) file.resize(file.size() - n);
        else if (std::strcmp(suffix, ".raw") == 0) return false;
    }
    const size_t type_cut = file.rfind('_');
    if (type_cut == std::string::npos) return false;
    const std::string type_text = file.substr(type_cut + 1);
    if (type_text != "uint8" && type_text != "uint16" && type_text != "int16" && type_text != "float32") return false;
    const size_t dims_cut = file.rfind('_', type_cut - 1);
    if (dims_cut == std::string::npos || dims_cut == 0 || type_cut == 0) return false;
    const std::string dims_text = file.substr(dims_cut + 1, type_cut - dims_cut - 1);
    const size_t x1 = dims_text.find('x'), x2 = dims_text.find('x', x1 + 1);
    if (x1 == std::string::npos || x2 == std::string::npos) return false;
    if (!parse_dim(dims_text.substr(0, x1), &dims[0]) || !parse_dim(dims_text.substr(x1 + 1, x2 - x1 - 1), &dims[1]) ||
        !parse_dim(dims_text.substr(x2 + 1), &dims[2]))
        return false;
    *name = file.substr(0, dims_cut);
    *type = parse_voxel_type(type_text);
    return true;
}

VolumeFile raw_layout(const std::string &path, const VolumeOverrides &o, PayloadRegion *region) {
    VolumeFile v;
    v.path = path;
    std::string name;
    uint32_t dims[3];
    hso_voxel_type type;
    const bool named = parse_volume_name(path, &name, dims, &type);
    v.name = named ? name : base_name(path);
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

void check_voxel_claim(const std::string &path, const uint32_t dims[3], const VolumeOverrides &o) {
    const uint64_t voxels = uint64_t(dims[0]) * dims[1] * dims[2];  // each <= 65535: no overflow
    if (voxels > o.max_voxels)
        throw ToolError(path + ": " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                        std::to_string(dims[2]) + " is " + std::to_string(voxels) + " voxels, more than the " +
                        std::to_string(o.max_voxels) + " a volume may have (--max-voxels N raises the limit)");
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
