#include "common/zlib/volume_formats.h"

#include <sys/stat.h>

#include <cstdio>
#include <cstring>

#include "common/core/directory_tree.h"
#include "common/core/header_text.h"
#include "common/core/slice_list.h"
#include "common/core/tool_error.h"
#include "common/zlib/metaimage_reader.h"
#include "common/zlib/nifti_reader.h"
#include "common/zlib/nrrd_reader.h"

namespace hso_tools {

namespace {
SliceStackLoader g_slice_stack_loader = nullptr;
SliceStackLoader g_dicom_loader = nullptr;

bool is_regular(const std::string &path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_dir(const std::string &path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

const char *const kNoDicomReader =
    "this build has no DICOM reader: install libgdcm-dev and rebuild (cmake finds GDCM by itself)";

void set_slice_stack_loader(SliceStackLoader loader) { g_slice_stack_loader = loader; }
void set_dicom_loader(SliceStackLoader loader) { g_dicom_loader = loader; }
bool have_dicom_loader() { return g_dicom_loader != nullptr; }

bool has_dicom_magic(const std::string &path) {
    // Only regular files are opened: reading a FIFO would block.
    if (!is_regular(path)) return false;
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    char head[132];
    const size_t n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    return n == sizeof head && std::memcmp(head + 128, "DICM", 4) == 0;
}

bool directory_has_dicom(const std::string &path) {
    bool found = false;
    try {
        walk_directory(path, [&](const std::string &file) {
            // PNG/TIFF slices are not opened here (a big stack would cost a read each); the slice
            // reader checks each one for the DICOM magic itself.
            if (ends_with_ci(file, ".png") || ends_with_ci(file, ".tif") || ends_with_ci(file, ".tiff")) return true;
            found = ends_with_ci(file, ".dcm") || has_dicom_magic(file);
            return !found;
        });
    } catch (const ToolError &) {
        return false;  // not listable, or too big to search: not taken for DICOM here
    }
    return found;
}

std::string detect_volume_format(const std::string &path) {
    if (is_dir(path) && directory_has_dicom(path)) return "dicom";
    if (is_slice_stack_path(path)) return "slices";
    if (ends_with_ci(path, ".dcm")) return "dicom";
    if (ends_with_ci(path, ".nrrd") || ends_with_ci(path, ".nhdr")) return "nrrd";
    if (ends_with_ci(path, ".mha") || ends_with_ci(path, ".mhd")) return "metaimage";
    if (ends_with_ci(path, ".nii") || ends_with_ci(path, ".nii.gz") || ends_with_ci(path, ".hdr") ||
        ends_with_ci(path, ".hdr.gz"))
        return "nifti";
    // An explicit raw name (.raw, .raw.gz, and so the NAME_XxYxZ_TYPE convention) wins over
    // sniffing: raw voxels may begin with any bytes, "NRRD0004" or a NIfTI header size included.
    if (ends_with_ci(path, ".raw") || ends_with_ci(path, ".raw.gz")) return "";
    if (has_nrrd_magic(path)) return "nrrd";
    if (has_dicom_magic(path)) return "dicom";
    if (has_nifti_header(path)) return "nifti";
    return "";
}

bool load_formatted_volume(const std::string &path, const VolumeOverrides &overrides,
                           void (*progress)(double, void *), void *user, VolumeFile *out) {
    const std::string format = detect_volume_format(path);
    if (format.empty()) return false;
    if (format == "dicom") {
        if (!g_dicom_loader) throw ToolError(path + ": DICOM data, but " + kNoDicomReader);
        *out = g_dicom_loader(path, overrides, progress, user);
    } else if (format == "slices") {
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
