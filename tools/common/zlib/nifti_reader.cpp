#include "common/zlib/nifti_reader.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

namespace {

constexpr uint64_t kHeaderBytes = 348;
// Byte offsets of the fields used, from the NIfTI-1 header layout.
constexpr size_t kDim = 40, kDatatype = 70, kBitpix = 72, kPixdim = 76, kVoxOffset = 108, kSclSlope = 112,
                 kSclInter = 116, kQformCode = 252, kSformCode = 254, kQuatern = 256, kQoffset = 268, kSrow = 280,
                 kMagic = 344;

struct RawHeader {
    std::vector<unsigned char> bytes;
    bool swap = false;  // the file's byte order differs from the host's

    template <class T>
    T get(size_t offset) const {
        unsigned char b[sizeof(T)];
        for (size_t i = 0; i < sizeof(T); ++i) b[i] = bytes[offset + (swap ? sizeof(T) - 1 - i : i)];
        T v;
        std::memcpy(&v, b, sizeof v);
        return v;
    }
};

// The name decides when it says something (.gz compressed; .nii, .hdr, .img not): sniffing never
// overrides it. Only a file sniffed as NIfTI, whose name says nothing, is tested for gzip.
Compression compression_of(const std::string &path) {
    if (ends_with_ci(path, ".gz")) return Compression::Deflate;
    for (const char *ext : {".nii", ".hdr", ".img"})
        if (ends_with_ci(path, ext)) return Compression::None;
    return starts_with_gzip_magic(path) ? Compression::Deflate : Compression::None;
}

std::string number(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(v));
    return buf;
}

RawHeader read_header(const std::string &path) {
    PayloadRegion region;
    region.path = path;
    region.compression = compression_of(path);
    open_regular_file(path);  // a missing file (or a FIFO) says so, rather than "not a NIfTI-1 file"
    RawHeader h;
    try {
        h.bytes = read_payload(region, kHeaderBytes);
    } catch (const ToolError &) {
        throw ToolError(path + ": not a NIfTI-1 file (shorter than its 348-byte header, or corrupt)");
    }
    const int32_t size = h.get<int32_t>(0);
    if (size != int32_t(kHeaderBytes)) {
        h.swap = true;
        if (h.get<int32_t>(0) != int32_t(kHeaderBytes)) {
            if (size == 540 || h.get<int32_t>(0) == 540) throw ToolError(path + ": NIfTI-2 files are not supported (NIfTI-1 only)");
            throw ToolError(path + ": not a NIfTI-1 file (sizeof_hdr is " + std::to_string(size) + ", not 348)");
        }
    }
    return h;
}

// The index-to-world map the header gives (sform first, as the standard prefers, then qform),
// in NIfTI's RAS world: axes[a] is the world step of index axis a (sform: its length is the
// spacing; qform: unit), origin where voxel 0 is. False when neither code is set.
bool orientation_axes(const RawHeader &h, double axes[3][3], double origin[3], const char **source) {
    if (h.get<int16_t>(kSformCode) > 0) {
        for (int row = 0; row < 3; ++row) {  // srow_x, srow_y, srow_z: one world coordinate each
            for (int a = 0; a < 3; ++a) axes[a][row] = double(h.get<float>(kSrow + 16 * size_t(row) + 4 * size_t(a)));
            origin[row] = double(h.get<float>(kSrow + 16 * size_t(row) + 12));
        }
        *source = "NIfTI sform";
        return true;
    }
    if (h.get<int16_t>(kQformCode) > 0) {
        const double b = h.get<float>(kQuatern), c = h.get<float>(kQuatern + 4), d = h.get<float>(kQuatern + 8);
        const double a = std::sqrt(1.0 - (b * b + c * c + d * d));  // NaN if the quaternion is invalid
        const double qfac = h.get<float>(kPixdim) < 0.0f ? -1.0 : 1.0;
        const double r[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                                {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                                {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
        for (int axis = 0; axis < 3; ++axis)  // a column of r; qfac -1 flips the third
            for (int row = 0; row < 3; ++row) axes[axis][row] = r[row][axis] * (axis == 2 ? qfac : 1.0);
        for (int row = 0; row < 3; ++row) origin[row] = double(h.get<float>(kQoffset + 4 * size_t(row)));
        *source = "NIfTI qform";
        return true;
    }
    return false;
}

SampleType datatype(const std::string &path, int16_t code, int16_t bitpix) {
    SampleType t;
    switch (code) {
        case 2: t = SampleType::UInt8; break;
        case 4: t = SampleType::Int16; break;
        case 8: t = SampleType::Int32; break;
        case 16: t = SampleType::Float32; break;
        case 64: t = SampleType::Float64; break;
        case 256: t = SampleType::Int8; break;
        case 512: t = SampleType::UInt16; break;
        case 768: t = SampleType::UInt32; break;
        default:
            throw ToolError(path + ": NIfTI datatype " + std::to_string(code) +
                            " is not supported (scalar 8/16/32-bit integers, float32, float64)");
    }
    if (bitpix != int16_t(8 * sample_bytes(t)))
        throw ToolError(path + ": NIfTI bitpix " + std::to_string(bitpix) + " contradicts datatype " +
                        std::to_string(code) + " (" + sample_type_name(t) + ")");
    return t;
}

}  // namespace

bool has_nifti_header(const std::string &path) {
    try {
        read_header(path);
        return true;
    } catch (const ToolError &) {
        return false;
    }
}

VolumeLayout nifti_layout(const std::string &path, const VolumeOverrides &overrides) {
    VolumeLayout layout;
    VolumeHeader &v = layout.header;
    PayloadRegion &region = layout.region;
    const RawHeader h = read_header(path);
    const char *magic = reinterpret_cast<const char *>(h.bytes.data() + kMagic);
    const bool single_file = std::memcmp(magic, "n+1", 4) == 0;
    if (!single_file && std::memcmp(magic, "ni1", 4) != 0)
        throw ToolError(path + ": NIfTI magic is neither 'n+1' nor 'ni1' (an ANALYZE 7.5 file?)");

    v.format = "nifti";
    layout.header_bytes = kHeaderBytes;
    v.big_endian = h.swap != host_is_big_endian();
    const int16_t rank = h.get<int16_t>(kDim);
    if (rank < 1 || rank > 7) throw ToolError(path + ": NIfTI dim[0] = " + std::to_string(rank) + " is outside 1..7");
    for (int a = 1; a <= rank; ++a) {
        const int16_t n = h.get<int16_t>(kDim + 2 * size_t(a));
        if (a <= 3) v.dims[a - 1] = checked_dim(n, path + ": NIfTI dim[" + std::to_string(a) + "]");
        else if (n != 1)
            throw ToolError(path + ": NIfTI dim[" + std::to_string(a) + "] = " + std::to_string(n) +
                            ": only 3D volumes are supported (this one has more than one volume)");
    }
    v.sample = datatype(path, h.get<int16_t>(kDatatype), h.get<int16_t>(kBitpix));
    for (int a = 0; a < 3 && a < rank; ++a) v.set_spacing(a, double(h.get<float>(kPixdim + 4 * size_t(a + 1))));

    double axes[3][3], origin[3];
    const char *source;
    if (orientation_axes(h, axes, origin, &source)) {
        for (int a = 0; a < 3; ++a) {  // RAS to the tools' LPS: x and y change sign
            axes[a][0] = -axes[a][0];
            axes[a][1] = -axes[a][1];
        }
        origin[0] = -origin[0];
        origin[1] = -origin[1];
        v.set_orientation(axes, origin, source);
        // The sform's columns carry the voxel size (nibabel and ITK take it from there); pixdim,
        // which should agree, is what the qform scales by.
        for (int a = 0; a < 3 && v.orientation.given && std::strcmp(source, "NIfTI sform") == 0; ++a) {
            const double size = std::sqrt(axes[a][0] * axes[a][0] + axes[a][1] * axes[a][1] + axes[a][2] * axes[a][2]);
            if (std::fabs(size - double(v.spacing[a])) <= 1e-4 * size) continue;
            v.notes.push_back("NIfTI sform gives voxel size " + number(float(size)) + " on axis " + std::to_string(a) +
                              ", pixdim " + number(v.spacing[a]) + "; the sform's is used");
            v.set_spacing(a, size);
        }
    }

    const float slope = h.get<float>(kSclSlope), inter = h.get<float>(kSclInter);
    // The standard: a slope of 0 means "no scaling"; NaN is what nibabel writes for the same. An
    // infinite slope, or a usable slope whose intercept is not finite, is damage: refused (as
    // nibabel does) rather than guessed at, since either guess gives other values. An intercept
    // left beside a slope that means "none" is reported, as it is not applied.
    if (std::isinf(slope)) throw ToolError(path + ": NIfTI scl_slope is " + number(slope) + "; the values cannot be scaled");
    if (std::isfinite(slope) && slope != 0.0f) {
        if (!std::isfinite(inter))
            throw ToolError(path + ": NIfTI scl_slope " + number(slope) + " comes with scl_inter " + number(inter) +
                            ": the value scaling is incomplete (damaged header?)");
        v.map.slope = double(slope);
        v.map.intercept = double(inter);
    } else if (inter != 0.0f && !std::isnan(inter)) {
        v.notes.push_back("NIfTI scl_inter " + number(inter) + " is ignored: scl_slope " + number(slope) +
                          " means no scaling");
    }

    const float offset = h.get<float>(kVoxOffset);
    if (!(offset >= 0.0f && offset < 1e12f) || offset != std::floor(offset))
        throw ToolError(path + ": NIfTI vox_offset " + std::to_string(offset) + " is not a whole, non-negative byte count");
    if (single_file) {
        if (offset < float(kHeaderBytes)) throw ToolError(path + ": NIfTI vox_offset " + std::to_string(offset) + " lies inside the header");
        region.path = path;
    } else {
        std::string image = path;
        if (ends_with_ci(image, ".hdr")) image.replace(image.size() - 4, 4, ".img");
        else if (ends_with_ci(image, ".hdr.gz")) image.replace(image.size() - 7, 7, ".img.gz");
        else throw ToolError(path + ": a NIfTI 'ni1' header should be a .hdr file beside its .img");
        region.path = image;
    }
    region.compression = compression_of(region.path);
    // vox_offset counts bytes of the uncompressed file, so it is skipped after decoding.
    if (region.compression == Compression::Deflate) region.skip = uint64_t(offset);
    else region.offset = uint64_t(offset);
    v.check_overrides(path, overrides);
    return layout;
}

VolumeFile load_nifti(const std::string &path, const VolumeOverrides &overrides,
                      void (*progress)(double, void *), void *user) {
    const VolumeLayout l = nifti_layout(path, overrides);
    return l.header.load(path, l.region, overrides, progress, user);
}

}  // namespace hso_tools
