#include "common/oiio/slice_stack_reader.h"

#include <OpenImageIO/imageio.h>

#include <cstring>

#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/slice_list.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/volume_formats.h"

namespace hso_tools {

namespace {

struct SliceShape {
    uint32_t width = 0, height = 0;
    hso_voxel_type type = HSO_VOXEL_UINT8;
    int channels = 1;
    bool grey_alpha = false;  // two channels, the second one alpha
};

// The reader a slice's name asks for ("" when the name says nothing): OpenImageIO would fall
// back to sniffing the content, and sniffing never overrides an explicit name.
const char *format_of_name(const std::string &file) {
    if (ends_with_ci(file, ".png")) return "png";
    if (ends_with_ci(file, ".tif") || ends_with_ci(file, ".tiff")) return "tiff";
    return "";
}

OIIO::TypeDesc pixel_type(hso_voxel_type t) {
    if (t == HSO_VOXEL_UINT16) return OIIO::TypeDesc::UINT16;
    if (t == HSO_VOXEL_INT16) return OIIO::TypeDesc::INT16;
    return OIIO::TypeDesc::UINT8;
}

// OpenImageIO reads a DICOM slice as its stored values, without rescale (no HU), spacing or
// position: a silently wrong volume. DICOM goes to the DICOM reader or is refused.
[[noreturn]] void refuse_dicom_slice(const std::string &file) {
    std::string msg = file + ": a DICOM file; DICOM slices are not read as images (their stored values are not "
                             "HU, their spacing and order are in the headers): ";
    if (have_dicom_loader())
        msg += "give the directory holding the series (or the file itself) instead of a slice pattern";
    else
        msg += kNoDicomReader;
    throw ToolError(msg);
}

std::unique_ptr<OIIO::ImageInput> open_slice(const std::string &file, SliceShape *shape) {
    // OpenImageIO opens the file by name, so the check can only come just before it: a FIFO
    // would block its open, a device (/dev/zero) would never end.
    const uint64_t file_size = check_regular_file(file);
    if (has_dicom_magic(file)) refuse_dicom_slice(file);
    // Grey+alpha slices are read as stored: by default OpenImageIO multiplies the grey values
    // by the alpha, which would change the voxels.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(file, &config);
    if (!in) throw ToolError(file + ": cannot read the slice (" + OIIO::geterror() + ")");
    // DICOM without the Part 10 preamble still reaches OpenImageIO's DICOM plugin.
    if (std::strcmp(in->format_name(), "dicom") == 0) refuse_dicom_slice(file);
    const std::string wanted = format_of_name(file);
    if (!wanted.empty() && wanted != in->format_name())
        throw ToolError(file + ": holds " + in->format_name() + " data, but its name says " + wanted);
    // A multi-page TIFF is a stack of its own; reading its first page as one slice would drop
    // the rest without a word, and its pages cannot be ordered among the other files' slices.
    if (in->seek_subimage(1, 0))
        throw ToolError(file + ": holds more than one page (image); a slice must be a single image (split the file "
                        "into one file per page, e.g. with tiffsplit)");
    if (!in->seek_subimage(0, 0)) throw ToolError(file + ": cannot read the slice (" + in->geterror() + ")");
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || uint64_t(spec.width) > HSO_MAX_DIM || uint64_t(spec.height) > HSO_MAX_DIM)
        throw ToolError(file + ": slice size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                        " is outside 1.." + std::to_string(HSO_MAX_DIM));
    if (spec.depth > 1) throw ToolError(file + ": a volume image, not a 2D slice");
    shape->width = uint32_t(spec.width);
    shape->height = uint32_t(spec.height);
    shape->channels = spec.nchannels;
    shape->grey_alpha = spec.nchannels == 2 && spec.alpha_channel == 1;
    if (spec.format == OIIO::TypeDesc::UINT8) shape->type = HSO_VOXEL_UINT8;
    else if (spec.format == OIIO::TypeDesc::UINT16) shape->type = HSO_VOXEL_UINT16;
    else if (spec.format == OIIO::TypeDesc::INT16) shape->type = HSO_VOXEL_INT16;
    else throw ToolError(file + ": " + spec.format.c_str() + " pixels; slices must be 8- or 16-bit integers");
    // Image compression (deflate in PNG, LZW or deflate in TIFF) stays below deflate's ratio; a
    // header that claims more pixels than that is lying, so it is refused before any allocation.
    const uint64_t bytes = uint64_t(spec.width) * uint64_t(spec.height) * (shape->type == HSO_VOXEL_UINT8 ? 1 : 2);
    if (bytes / kMaxDeflateRatio > file_size + 1024)
        throw ToolError(file + ": the header claims " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                        " pixels, more than the file can hold");
    return in;
}

}  // namespace

VolumeFile load_slice_stack(const std::string &path, const VolumeOverrides &o,
                            void (*progress)(double, void *), void *user) {
    if (o.has_dims || o.has_type)
        throw UsageError(path + ": --dims and --type are for headerless raw files; slice images give them");
    const std::vector<std::string> files = list_slices(path);
    SliceShape first;
    open_slice(files[0], &first);
    const uint32_t claimed[3] = {first.width, first.height, uint32_t(files.size())};  // at most HSO_MAX_DIM files
    check_voxel_claim(path, claimed, o);  // before the other slices' headers are opened
    // Check every header before allocating, so one odd slice fails fast and cheaply.
    for (size_t k = 1; k < files.size(); ++k) {
        SliceShape s;
        open_slice(files[k], &s);
        if (s.width != first.width || s.height != first.height || s.type != first.type)
            throw ToolError(files[k] + ": slice is " + std::to_string(s.width) + "x" + std::to_string(s.height) + " " +
                            voxel_type_name(s.type) + ", but " + files[0] + " is " + std::to_string(first.width) + "x" +
                            std::to_string(first.height) + " " + voxel_type_name(first.type));
    }
    VolumeFile v;
    v.path = path;
    std::string stem = path;
    while (stem.size() > 1 && stem.back() == '/') stem.pop_back();
    v.name = file_name_of(stem);
    v.format = "slices";
    v.type = first.type;
    v.dims[0] = first.width;
    v.dims[1] = first.height;
    v.dims[2] = uint32_t(files.size());
    for (int a = 0; a < 3; ++a) v.spacing[a] = o.has_spacing ? o.spacing[a] : 1.0f;
    if (first.grey_alpha)
        v.notes.push_back("slices are grey with alpha; the grey values are used as stored, the alpha is ignored");
    else if (first.channels > 1)
        v.notes.push_back("slices have " + std::to_string(first.channels) + " channels; the first one is used");
    const size_t slice_bytes = size_t(first.width) * first.height * v.voxel_bytes();
    check_volume_bytes(path, uint64_t(slice_bytes) * files.size());
    v.storage.assign((slice_bytes * files.size() + 1) / 2, 0);
    unsigned char *out = reinterpret_cast<unsigned char *>(v.storage.data());
    for (size_t k = 0; k < files.size(); ++k) {
        SliceShape s;
        auto in = open_slice(files[k], &s);
        if (!in->read_image(0, 0, 0, 1, pixel_type(v.type), out + k * slice_bytes))
            throw ToolError(files[k] + ": cannot decode the slice (" + in->geterror() + ")");
        in->close();
        if (progress) progress(double(k + 1) / double(files.size()), user);
    }
    return v;
}

void enable_slice_stacks() { set_slice_stack_loader(load_slice_stack); }

}  // namespace hso_tools
