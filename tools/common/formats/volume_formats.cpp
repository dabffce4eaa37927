#include "volume_formats.h"

#include "../tool_error.h"
#include "header_text.h"
#include "metaimage_reader.h"
#include "nifti_reader.h"
#include "nrrd_reader.h"
#include "slice_list.h"

namespace hso_tools {

namespace {
SliceStackLoader g_slice_stack_loader = nullptr;
}

void set_slice_stack_loader(SliceStackLoader loader) { g_slice_stack_loader = loader; }

std::string detect_volume_format(const std::string &path) {
    if (is_slice_stack_path(path)) return "slices";
    if (ends_with_ci(path, ".nrrd") || ends_with_ci(path, ".nhdr")) return "nrrd";
    if (ends_with_ci(path, ".mha") || ends_with_ci(path, ".mhd")) return "metaimage";
    if (ends_with_ci(path, ".nii") || ends_with_ci(path, ".nii.gz") || ends_with_ci(path, ".hdr") ||
        ends_with_ci(path, ".hdr.gz"))
        return "nifti";
    // An explicit raw name (.raw, .raw.gz, and so the NAME_XxYxZ_TYPE convention) wins over
    // sniffing: raw voxels may begin with any bytes, "NRRD0004" or a NIfTI header size included.
    if (ends_with_ci(path, ".raw") || ends_with_ci(path, ".raw.gz")) return "";
    if (has_nrrd_magic(path)) return "nrrd";
    if (has_nifti_header(path)) return "nifti";
    return "";
}

bool load_formatted_volume(const std::string &path, const VolumeOverrides &overrides,
                           void (*progress)(double, void *), void *user, VolumeFile *out) {
    const std::string format = detect_volume_format(path);
    if (format.empty()) return false;
    if (format == "slices") {
        if (!g_slice_stack_loader)
            throw ToolError(path + ": a slice stack, but this program was built without the OpenImageIO slice reader");
        *out = g_slice_stack_loader(path, overrides, progress, user);
    } else if (format == "nrrd") {
        *out = load_nrrd(path, overrides, progress, user);
    } else if (format == "metaimage") {
        *out = load_metaimage(path, overrides, progress, user);
    } else {
        *out = load_nifti(path, overrides, progress, user);
    }
    return true;
}

}  // namespace hso_tools
