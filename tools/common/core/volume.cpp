#include "common/core/volume.h"

#include <cstring>

#include "common/core/header_text.h"
#include "common/core/tool_error.h"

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

static bool parse_dim(const std::string &text, uint32_t *out) {
    if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = uint32_t(std::stoul(text));
    return true;
}

bool parse_volume_name(const std::string &path, std::string *name, uint32_t dims[3],
                       hso_voxel_type *type) {
    // NAME_XxYxZ_TYPE.raw[.gz]: peel the suffixes off the end, so NAME may hold underscores.
    std::string file = file_name_of(path);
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

void check_voxel_claim(const std::string &path, const uint32_t dims[3], const VolumeOverrides &o) {
    const uint64_t voxels = uint64_t(dims[0]) * dims[1] * dims[2];  // each <= 65535: no overflow
    if (voxels > o.max_voxels)
        throw ToolError(path + ": " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                        std::to_string(dims[2]) + " is " + std::to_string(voxels) + " voxels, more than the " +
                        std::to_string(o.max_voxels) + " a volume may have (--max-voxels N raises the limit)");
}

}  // namespace hso_tools
