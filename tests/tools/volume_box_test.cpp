// Box reads (load_volume_box, read_volume_info): for every format and voxel type a box read
// accepts, each box's voxels, dims and metadata must equal what load_volume gives at those
// indices, and it must read no more of the payload than the box needs; files whose whole read
// decides the type or the values from the values must be refused, as must bad boxes.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/zlib/box_source.h"
#include "common/zlib/volume_file.h"
#include "formats/format_fixtures.h"
#include "support/data_skip.h"

using namespace hso_test;
using hso_tools::BoxReadStats;
using hso_tools::load_volume;
using hso_tools::load_volume_box;
using hso_tools::load_volume_box_counted;
using hso_tools::read_volume_info;
using hso_tools::VolumeFile;
using hso_tools::VolumeOverrides;
using hso_tools::VoxelBox;

namespace {

constexpr uint32_t kDims[3] = {7, 5, 4};  // odd sizes: no axis is a power of two
constexpr uint64_t kVoxels = 7 * 5 * 4;

// Bytes that differ from voxel to voxel and byte to byte (so a shifted or swapped read shows).
Bytes noise(uint64_t n, uint32_t seed) {
    Bytes b(n);
    uint32_t x = seed * 2654435761u + 12345u;
    for (uint64_t i = 0; i < n; ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        b[i] = uint8_t(x >> 24);
    }
    return b;
}

std::vector<VoxelBox> boxes() {
    return {
        {{0, 0, 0}, {7, 5, 4}},  // the whole volume
        {{3, 2, 1}, {4, 3, 2}},  // one voxel
        {{0, 0, 0}, {1, 1, 1}},  // the first corner
        {{6, 4, 3}, {7, 5, 4}},  // the last corner (the payload's last byte)
        {{1, 1, 1}, {5, 4, 3}},  // inner
        {{0, 1, 1}, {2, 4, 3}},  // touching each face in turn
        {{5, 1, 1}, {7, 4, 3}},
        {{1, 0, 1}, {5, 2, 3}},
        {{1, 3, 1}, {5, 5, 3}},
        {{1, 1, 0}, {5, 4, 2}},
        {{1, 1, 2}, {5, 4, 4}},
        {{0, 1, 1}, {7, 4, 3}},  // whole x rows: each z-slice's rows are one read
        {{0, 0, 1}, {7, 5, 3}},  // whole slices: one read
        {{1, 0, 1}, {4, 5, 4}},  // odd sizes
    };
}

std::string box_text(const VoxelBox &b) {
    std::string s;
    for (int a = 0; a < 3; ++a) s += std::to_string(b.first[a]) + ".." + std::to_string(b.end[a]) + (a < 2 ? " " : "");
    return s;
}

const unsigned char *voxel_at(const VolumeFile &v, uint64_t x, uint64_t y, uint64_t z) {
    return reinterpret_cast<const unsigned char *>(v.voxels()) + ((z * v.dims[1] + y) * v.dims[0] + x) * v.voxel_bytes();
}

// Number of x-runs that do not touch in the file: what a stored box read must make as reads.
uint64_t expected_reads(const VoxelBox &b) {
    const bool full_x = b.first[0] == 0 && b.end[0] == kDims[0], full_y = b.first[1] == 0 && b.end[1] == kDims[1];
    const uint64_t ny = b.end[1] - b.first[1], nz = b.end[2] - b.first[2];
    return full_x ? (full_y ? 1 : nz) : ny * nz;
}

// The payload byte of the box's first voxel.
uint64_t start_offset(const VoxelBox &b, uint64_t sample) {
    return ((uint64_t(b.first[2]) * kDims[1] + b.first[1]) * kDims[0] + b.first[0]) * sample;
}

// One past the payload byte of the box's last voxel.
uint64_t end_offset(const VoxelBox &b, uint64_t sample) {
    return ((uint64_t(b.end[2] - 1) * kDims[1] + (b.end[1] - 1)) * kDims[0] + b.end[0]) * sample;
}

// The message of the ToolError that f() throws ("" if none is thrown).
template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "";
}

std::string box_error(const std::string &path, const VoxelBox &b) {
    return error_of([&] { load_volume_box(path, VolumeOverrides{}, b); });
}

std::string info_error(const std::string &path) {
    return error_of([&] { read_volume_info(path, VolumeOverrides{}); });
}

bool contains(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

// Metadata a box read and read_volume_info must share with the whole read.
void check_same_metadata(const VolumeFile &whole, const VolumeFile &part) {
    CHECK(part.name == whole.name);
    CHECK(part.format == whole.format);
    CHECK(part.type == whole.type);
    CHECK(part.notes == whole.notes);
    CHECK(part.orientation.given == whole.orientation.given);
    CHECK(part.orientation.source == whole.orientation.source);
    for (int a = 0; a < 3; ++a) {
        CHECK(part.spacing[a] == whole.spacing[a]);
        CHECK(part.orientation.origin[a] == whole.orientation.origin[a]);
        for (int b = 0; b < 3; ++b) CHECK(part.orientation.direction[a][b] == whole.orientation.direction[a][b]);
    }
}

// How the payload sits in the file, for the read-count checks.
struct Layout {
    bool compressed = false;
    uint64_t skip = 0;    // compressed: decoded bytes before the voxels
    uint64_t sample = 1;  // bytes per stored sample
};

// Every box of `path` against load_volume: voxels, dims, metadata and what was read.
void check_boxes(const std::string &path, const Layout &layout) {
    CAPTURE(path);
    const VolumeFile whole = load_volume(path, VolumeOverrides{});
    REQUIRE(whole.dims[0] == kDims[0]);
    REQUIRE(whole.dims[1] == kDims[1]);
    REQUIRE(whole.dims[2] == kDims[2]);
    CHECK(whole.global_dims[0] == 0);  // a whole read is not a box
    const VolumeFile info = read_volume_info(path, VolumeOverrides{});
    check_same_metadata(whole, info);
    CHECK(info.storage.empty());
    for (int a = 0; a < 3; ++a) CHECK(info.dims[a] == whole.dims[a]);
    for (const VoxelBox &b : boxes()) {
        CAPTURE(box_text(b));
        BoxReadStats stats;
        stats.stored_bytes = 999;  // must be reset by the read
        const VolumeFile v = load_volume_box_counted(path, VolumeOverrides{}, b, &stats);
        check_same_metadata(whole, v);
        for (int a = 0; a < 3; ++a) {
            CHECK(v.dims[a] == b.end[a] - b.first[a]);
            CHECK(v.global_dims[a] == kDims[a]);
            CHECK(v.box_first[a] == b.first[a]);
        }
        CHECK(v.storage.size() == (v.voxel_count() * v.voxel_bytes() + 1) / 2);  // the box, not the volume
        uint64_t differing = 0;
        for (uint32_t z = b.first[2]; z < b.end[2]; ++z)
            for (uint32_t y = b.first[1]; y < b.end[1]; ++y)
                for (uint32_t x = b.first[0]; x < b.end[0]; ++x)
                    differing += std::memcmp(voxel_at(whole, x, y, z),
                                             voxel_at(v, x - b.first[0], y - b.first[1], z - b.first[2]),
                                             whole.voxel_bytes()) != 0;
        CHECK(differing == 0);
        if (layout.compressed) {
            CHECK(stats.stored_bytes == 0);
            CHECK(stats.decoded_bytes == layout.skip + end_offset(b, layout.sample));
            CHECK(stats.compressed_bytes > 0);
        } else {
            CHECK(stats.stored_bytes == v.voxel_count() * layout.sample);
            CHECK(stats.stored_reads == expected_reads(b));
            CHECK(stats.decoded_bytes == 0);
            CHECK(stats.gap_bytes == 0);
            // Whole-page reads (the brick renderer's): the same voxels, the box's bytes plus
            // the gaps between its runs (all under a page here), in one read.
            BoxReadStats pages;
            const VolumeFile p = hso_tools::BoxSource(path, VolumeOverrides{}).read(b, &pages, true);
            CHECK(p.storage == v.storage);
            CHECK(pages.stored_bytes == v.voxel_count() * layout.sample + pages.gap_bytes);
            CHECK(pages.stored_bytes == end_offset(b, layout.sample) - start_offset(b, layout.sample));
            CHECK(pages.stored_reads == 1);
        }
    }
}

struct TypeCase {
    const char *raw_name;    // in a raw file name
    const char *nrrd;        // NRRD type
    const char *metaimage;   // MetaImage ElementType
    int16_t nifti_datatype;
    uint64_t bytes;
};
const TypeCase kTypes[] = {{"uint8", "uchar", "MET_UCHAR", 2, 1},
                           {"uint16", "ushort", "MET_USHORT", 512, 2},
                           {"int16", "short", "MET_SHORT", 4, 2},
                           {"float32", "float", "MET_FLOAT", 16, 4}};

std::string nrrd_header(const TypeCase &t, bool big_endian, const std::string &encoding, const std::string &tail) {
    return "NRRD0004\ntype: " + std::string(t.nrrd) + "\ndimension: 3\nsizes: 7 5 4\nspacings: 0.5 1.5 2\n"
           "encoding: " + encoding + "\nendian: " + (big_endian ? "big" : "little") + "\n" + tail;
}

std::string meta_header(const TypeCase &t, bool big_endian, bool compressed, const std::string &data_file) {
    return "ObjectType = Image\nNDims = 3\nDimSize = 7 5 4\nElementSpacing = 0.5 1.5 2\n"
           "TransformMatrix = 0 1 0 1 0 0 0 0 1\nOffset = 10 20 30\nElementType = " + std::string(t.metaimage) +
           "\nBinaryDataByteOrderMSB = " + (big_endian ? "True" : "False") +
           "\nCompressedData = " + (compressed ? "True" : "False") + "\nElementDataFile = " + data_file + "\n";
}

NiftiFields nifti_fields(const TypeCase &t, bool big_endian) {
    NiftiFields f;
    f.dims[0] = 7;
    f.dims[1] = 5;
    f.dims[2] = 4;
    f.datatype = t.nifti_datatype;
    f.bitpix = int16_t(8 * t.bytes);
    f.pixdim[0] = 0.5f;
    f.pixdim[1] = 1.5f;
    f.pixdim[2] = 2.0f;
    f.sform_code = 1;
    f.srow[0][0] = -0.5f;  // an x flip and an origin, so orientation is compared for real
    f.srow[1][1] = 1.5f;
    f.srow[2][2] = 2.0f;
    f.srow[0][3] = 3.0f;
    f.big_endian = big_endian;
    return f;
}

}  // namespace

TEST_CASE("Raw and raw.gz box reads give load_volume's voxels, reading only the box") {
    TempDir t;
    uint32_t seed = 1;
    for (const TypeCase &type : kTypes) {
        const Bytes payload = noise(kVoxels * type.bytes, seed++);
        const std::string name = std::string("box_7x5x4_") + type.raw_name + ".raw";
        write_file(t.path(name), payload);
        write_file(t.path(name + ".gz"), gzip_bytes(payload));
        check_boxes(t.path(name), Layout{false, 0, type.bytes});
        check_boxes(t.path(name + ".gz"), Layout{true, 0, type.bytes});
    }
    // The real check, independent of load_volume: the voxel at (2, 3, 1) of the uint16 file.
    const Bytes u16 = noise(kVoxels * 2, 2);
    const VolumeFile v = load_volume_box(t.path("box_7x5x4_uint16.raw.gz"), VolumeOverrides{}, {{2, 3, 1}, {3, 4, 2}});
    CHECK(std::memcmp(v.voxels(), &u16[((1 * 5 + 3) * 7 + 2) * 2], 2) == 0);
}

TEST_CASE("NRRD box reads: raw, gzip, byte and line skip, detached headers, both byte orders") {
    TempDir t;
    uint32_t seed = 10;
    for (const TypeCase &type : kTypes)
        for (bool big : {false, true}) {
            CAPTURE(type.nrrd);
            CAPTURE(big);
            const Bytes payload = noise(kVoxels * type.bytes, seed++);
            const std::string stem = std::string(type.nrrd) + (big ? "_be" : "_le");
            write_file(t.path(stem + "_raw.nrrd"), concat(text_bytes(nrrd_header(type, big, "raw", "\n")), payload));
            write_file(t.path(stem + "_gz.nrrd"),
                       concat(text_bytes(nrrd_header(type, big, "gzip", "\n")), gzip_bytes(payload)));
            // byte skip: 5 junk bytes before the voxels (stored: in the file; gzip: in the decoded stream)
            const Bytes junk = noise(5, seed++);
            write_file(t.path(stem + "_skip.raw"), concat(junk, payload));
            write_file(t.path(stem + "_skip.gz"), gzip_bytes(concat(junk, payload)));
            write_text(t.path(stem + "_skip_raw.nhdr"),
                       nrrd_header(type, big, "raw", "byte skip: 5\ndata file: " + stem + "_skip.raw\n"));
            write_text(t.path(stem + "_skip_gz.nhdr"),
                       nrrd_header(type, big, "gzip", "byte skip: 5\ndata file: " + stem + "_skip.gz\n"));
            // line skip: two text lines before the voxels of a detached data file
            write_file(t.path(stem + "_lines.raw"), concat(text_bytes("a text line\nanother\n"), payload));
            write_text(t.path(stem + "_lines.nhdr"),
                       nrrd_header(type, big, "raw", "line skip: 2\ndata file: " + stem + "_lines.raw\n"));
            check_boxes(t.path(stem + "_lines.nhdr"), Layout{false, 0, type.bytes});
            // byte skip -1: the voxels are the data file's last bytes
            write_text(t.path(stem + "_end.nhdr"),
                       nrrd_header(type, big, "raw", "byte skip: -1\ndata file: " + stem + "_skip.raw\n"));
            check_boxes(t.path(stem + "_end.nhdr"), Layout{false, 0, type.bytes});
            check_boxes(t.path(stem + "_raw.nrrd"), Layout{false, 0, type.bytes});
            check_boxes(t.path(stem + "_gz.nrrd"), Layout{true, 0, type.bytes});
            check_boxes(t.path(stem + "_skip_raw.nhdr"), Layout{false, 0, type.bytes});
            check_boxes(t.path(stem + "_skip_gz.nhdr"), Layout{true, 5, type.bytes});
        }
}

TEST_CASE("NIfTI-1 box reads: .nii, .nii.gz and .hdr/.img, both byte orders") {
    TempDir t;
    uint32_t seed = 40;
    for (const TypeCase &type : kTypes)
        for (bool big : {false, true}) {
            CAPTURE(type.raw_name);
            CAPTURE(big);
            const Bytes payload = noise(kVoxels * type.bytes, seed++);
            const std::string stem = std::string(type.raw_name) + (big ? "_be" : "_le");
            NiftiFields f = nifti_fields(type, big);
            const Bytes single = concat(nifti_header(f), payload);
            write_file(t.path(stem + ".nii"), single);
            write_file(t.path(stem + ".nii.gz"), gzip_bytes(single));
            f.magic = "ni1";
            f.vox_offset = 0;
            Bytes pair_header = nifti_header(f);
            pair_header.resize(348);
            write_file(t.path(stem + ".hdr"), pair_header);
            write_file(t.path(stem + ".img"), payload);
            check_boxes(t.path(stem + ".nii"), Layout{false, 0, type.bytes});
            check_boxes(t.path(stem + ".nii.gz"), Layout{true, 352, type.bytes});
            check_boxes(t.path(stem + ".hdr"), Layout{false, 0, type.bytes});
        }
}

TEST_CASE("MetaImage box reads: .mha, .mhd, zlib-compressed, both byte orders") {
    TempDir t;
    uint32_t seed = 70;
    for (const TypeCase &type : kTypes)
        for (bool big : {false, true}) {
            CAPTURE(type.metaimage);
            CAPTURE(big);
            const Bytes payload = noise(kVoxels * type.bytes, seed++);
            const std::string stem = std::string(type.raw_name) + (big ? "_be" : "_le");
            write_file(t.path(stem + ".mha"), concat(text_bytes(meta_header(type, big, false, "LOCAL")), payload));
            write_file(t.path(stem + "_z.mha"),
                       concat(text_bytes(meta_header(type, big, true, "LOCAL")), zlib_bytes(payload)));
            write_file(t.path(stem + ".data"), payload);
            write_text(t.path(stem + ".mhd"), meta_header(type, big, false, stem + ".data"));
            check_boxes(t.path(stem + ".mha"), Layout{false, 0, type.bytes});
            check_boxes(t.path(stem + "_z.mha"), Layout{true, 0, type.bytes});
            check_boxes(t.path(stem + ".mhd"), Layout{false, 0, type.bytes});
        }
}

TEST_CASE("A box outside the volume or empty is refused") {
    TempDir t;
    write_file(t.path("box_7x5x4_uint8.raw"), noise(kVoxels, 3));
    const std::string path = t.path("box_7x5x4_uint8.raw");
    for (const VoxelBox &b : std::vector<VoxelBox>{{{0, 0, 0}, {8, 5, 4}},
                                                   {{0, 0, 0}, {7, 6, 4}},
                                                   {{0, 0, 0}, {7, 5, 5}},
                                                   {{7, 0, 0}, {8, 1, 1}},
                                                   {{2, 2, 2}, {2, 3, 3}},  // empty in x
                                                   {{2, 3, 2}, {3, 1, 3}},  // end before first
                                                   {{0, 0, 0}, {0, 0, 0}},
                                                   {{0, 0, 4000000000u}, {1, 1, 4000000001u}}}) {
        CAPTURE(box_text(b));
        CHECK(contains(box_error(path, b), "is empty or not inside the volume's 7x5x4 voxels"));
    }
}

TEST_CASE("Box reads refuse formats and types whose whole read decides from the values") {
    TempDir t;
    const Bytes u8 = noise(kVoxels, 5);
    // NRRD text encoding, DICOM and slice stacks: not supported at all.
    write_text(t.path("text.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 2\nencoding: text\n\n1 2\n");
    CHECK(load_volume(t.path("text.nrrd"), VolumeOverrides{}).dims[2] == 2);
    CHECK(contains(box_error(t.path("text.nrrd"), {{0, 0, 0}, {1, 1, 1}}),
                   "box reads are not supported for NRRD text encoding"));
    write_file(t.path("scan.dcm"), u8);
    CHECK(contains(box_error(t.path("scan.dcm"), {{0, 0, 0}, {1, 1, 1}}), "box reads are not supported for DICOM"));
    CHECK(contains(info_error(t.path("scan.dcm")), "box reads are not supported for DICOM"));
    CHECK(contains(box_error(t.path("slice_%03d.png"), {{0, 0, 0}, {1, 1, 1}}),
                   "box reads are not supported for slice stacks"));

    // Stored types the whole read converts by their values: int8, int32, uint32, float64, and
    // any value scaling. Each file here loads whole; its box read and info are refused.
    const std::string refusal = "box reads need voxels stored as uint8/uint16/int16/float32 without value scaling";
    Bytes small_values(kVoxels * 8, 0);  // zeros: every conversion succeeds on the whole file
    for (const char *nrrd_type : {"signed char", "int", "uint", "double"}) {
        CAPTURE(nrrd_type);
        const std::string path = t.path(std::string(nrrd_type).substr(0, 3) + ".nrrd");
        const uint64_t bytes = std::string(nrrd_type) == "double" ? 8 : (std::string(nrrd_type) == "signed char" ? 1 : 4);
        write_file(path, concat(text_bytes("NRRD0004\ntype: " + std::string(nrrd_type) +
                                           "\ndimension: 3\nsizes: 7 5 4\nencoding: raw\nendian: little\n\n"),
                                Bytes(small_values.begin(), small_values.begin() + long(kVoxels * bytes))));
        CHECK(load_volume(path, VolumeOverrides{}).dims[0] == 7);
        CHECK(contains(box_error(path, {{0, 0, 0}, {7, 5, 4}}), refusal));
        CHECK(contains(info_error(path), refusal));
    }
    TypeCase int16 = kTypes[2];
    NiftiFields f = nifti_fields(int16, false);
    f.slope = 2;
    f.intercept = -1024;  // whole read: applied (exact), giving int16 from the values' range
    write_file(t.path("scaled.nii"), concat(nifti_header(f), Bytes(kVoxels * 2, 0)));
    CHECK(contains(box_error(t.path("scaled.nii"), {{0, 0, 0}, {1, 1, 1}}), refusal + "; this nifti file stores int16 with value scaling"));
    f = nifti_fields(kTypes[3], false);
    f.slope = 0.5f;
    write_file(t.path("scaled_float.nii"), concat(nifti_header(f), Bytes(kVoxels * 4, 0)));
    CHECK(contains(box_error(t.path("scaled_float.nii"), {{0, 0, 0}, {1, 1, 1}}), refusal));
    f.datatype = 8;  // int32
    f.slope = 0;
    write_file(t.path("int32.nii"), concat(nifti_header(f), Bytes(kVoxels * 4, 0)));
    CHECK(contains(box_error(t.path("int32.nii"), {{0, 0, 0}, {1, 1, 1}}), refusal));
    write_file(t.path("int.mha"), concat(text_bytes("NDims = 3\nDimSize = 7 5 4\nElementType = MET_INT\n"
                                                    "ElementDataFile = LOCAL\n"),
                                         Bytes(kVoxels * 4, 0)));
    CHECK(contains(box_error(t.path("int.mha"), {{0, 0, 0}, {1, 1, 1}}), refusal));

    // A NIfTI slope of 0 means no scaling: that one is accepted, and agrees with the whole read.
    f = nifti_fields(int16, false);
    f.slope = 0;
    f.intercept = 5;  // ignored by both reads, with the same note
    write_file(t.path("unscaled.nii"), concat(nifti_header(f), noise(kVoxels * 2, 6)));
    check_boxes(t.path("unscaled.nii"), Layout{false, 0, 2});
}

TEST_CASE("Box reads of truncated, lying or overlong files") {
    TempDir t;
    const Bytes payload = noise(kVoxels * 2, 7);
    const VoxelBox first_voxel{{0, 0, 0}, {1, 1, 1}}, last_voxel{{6, 4, 3}, {7, 5, 4}};
    // Stored: the whole payload must fit, whichever box is asked for.
    write_file(t.path("short_7x5x4_uint16.raw"), Bytes(payload.begin(), payload.end() - 1));
    CHECK(contains(box_error(t.path("short_7x5x4_uint16.raw"), first_voxel), "truncated"));
    CHECK(contains(info_error(t.path("short_7x5x4_uint16.raw")), "truncated"));
    write_file(t.path("long_7x5x4_uint16.raw"), concat(payload, Bytes(1, 0)));
    CHECK(contains(box_error(t.path("long_7x5x4_uint16.raw"), first_voxel), "holds more than"));
    const std::string header = nrrd_header(kTypes[1], false, "raw", "\n");
    write_file(t.path("short.nrrd"), concat(text_bytes(header), Bytes(payload.begin(), payload.end() - 3)));
    CHECK(contains(box_error(t.path("short.nrrd"), first_voxel), "truncated file"));
    // A lying header: 65535^3 voxels in a few bytes, refused before anything is allocated.
    write_file(t.path("lie.nrrd"), concat(text_bytes("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 65535 65535 65535\n"
                                                     "encoding: raw\nendian: little\n\n"),
                                          payload));
    CHECK(contains(box_error(t.path("lie.nrrd"), first_voxel), "truncated file"));
    write_file(t.path("lie_gz.nrrd"),
               concat(text_bytes("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 65535 65535 65535\n"
                                 "encoding: gzip\nendian: little\n\n"),
                      gzip_bytes(payload)));
    CHECK(contains(box_error(t.path("lie_gz.nrrd"), first_voxel), "cannot hold that much"));

    // Compressed: decoding stops after the box, so a box before the damage reads (documented);
    // the box that holds the payload's last byte finds it, as the whole read does.
    const Bytes gz = gzip_bytes(payload);
    write_file(t.path("cut_7x5x4_uint16.raw.gz"), Bytes(gz.begin(), gz.end() - 12));
    CHECK(contains(error_of([&] { load_volume(t.path("cut_7x5x4_uint16.raw.gz"), VolumeOverrides{}); }), "truncated"));
    CHECK(contains(box_error(t.path("cut_7x5x4_uint16.raw.gz"), last_voxel), "truncated"));
    const VolumeFile early = load_volume_box(t.path("cut_7x5x4_uint16.raw.gz"), VolumeOverrides{}, first_voxel);
    CHECK(std::memcmp(early.voxels(), payload.data(), 2) == 0);
    write_file(t.path("half_7x5x4_uint16.raw.gz"), Bytes(gz.begin(), gz.begin() + long(gz.size() / 2)));
    CHECK(contains(box_error(t.path("half_7x5x4_uint16.raw.gz"), {{0, 0, 3}, {7, 5, 4}}), "truncated"));
    write_file(t.path("extra_7x5x4_uint16.raw.gz"), gzip_bytes(concat(payload, Bytes(4, 1))));
    CHECK(contains(box_error(t.path("extra_7x5x4_uint16.raw.gz"), last_voxel), "holds more than"));
    CHECK(load_volume_box(t.path("extra_7x5x4_uint16.raw.gz"), VolumeOverrides{}, first_voxel).dims[0] == 1);
    // Data after a header format's voxels is a note, in the last box as in the whole read.
    write_file(t.path("tail_gz.nrrd"), concat(text_bytes(nrrd_header(kTypes[1], false, "gzip", "\n")),
                                               gzip_bytes(concat(payload, Bytes(4, 1)))));
    const VolumeFile whole = load_volume(t.path("tail_gz.nrrd"), VolumeOverrides{});
    REQUIRE(whole.notes.size() == 1);
    CHECK(load_volume_box(t.path("tail_gz.nrrd"), VolumeOverrides{}, last_voxel).notes == whole.notes);
    write_file(t.path("tail.nrrd"), concat(text_bytes(header), concat(payload, Bytes(4, 1))));
    const std::vector<std::string> stored_notes = load_volume(t.path("tail.nrrd"), VolumeOverrides{}).notes;
    REQUIRE(stored_notes.size() == 1);
    CHECK(load_volume_box(t.path("tail.nrrd"), VolumeOverrides{}, first_voxel).notes == stored_notes);
    CHECK(read_volume_info(t.path("tail.nrrd"), VolumeOverrides{}).notes == stored_notes);
    // A compressed payload's tail is seen only by decoding to it: the info cannot say (volume_file.h).
    CHECK(read_volume_info(t.path("tail_gz.nrrd"), VolumeOverrides{}).notes.empty());
}

TEST_CASE("A box of a shared dataset equals load_volume's voxels") {
    const std::string path = hso_test::data_dir() + "/tooth_103x94x161_uint8.raw.gz";
    struct stat st;
    if (stat(path.c_str(), &st) != 0) {
        hso_test::skip_for_missing_data("../shared/data is missing: the shared-dataset box read is not checked");
        return;
    }
    const VolumeFile whole = load_volume(path, VolumeOverrides{});
    const VoxelBox b{{20, 31, 40}, {83, 70, 121}};
    BoxReadStats stats;
    const VolumeFile v = load_volume_box_counted(path, VolumeOverrides{}, b, &stats);
    CHECK(v.dims[0] == 63);
    CHECK(v.global_dims[2] == 161);
    check_same_metadata(whole, v);
    uint64_t differing = 0, nonzero = 0;
    for (uint32_t z = b.first[2]; z < b.end[2]; ++z)
        for (uint32_t y = b.first[1]; y < b.end[1]; ++y)
            for (uint32_t x = b.first[0]; x < b.end[0]; ++x) {
                const unsigned char value = *voxel_at(v, x - b.first[0], y - b.first[1], z - b.first[2]);
                differing += *voxel_at(whole, x, y, z) != value;
                nonzero += value != 0;
            }
    CHECK(differing == 0);
    CHECK(nonzero > 0);
    CHECK(stats.decoded_bytes == (uint64_t(120) * 94 + 69) * 103 + 83);
    CHECK(stats.decoded_bytes < whole.voxel_count());
}

TEST_CASE("A box read of an attached header reads the header, not the voxels after it") {
    TempDir t;
    const uint32_t big[3] = {64, 64, 32};
    const Bytes payload = noise(uint64_t(big[0]) * big[1] * big[2], 9);
    const std::string sizes = "sizes: 64 64 32\n";
    // Headers of a few lines, and ones longer than the first 4 KiB piece, with the blank line
    // (NRRD) or the ElementDataFile line (MetaImage) anywhere relative to the pieces' edges.
    for (size_t pad : {size_t(0), size_t(4080), size_t(4086), size_t(4090), size_t(9000)}) {
        CAPTURE(pad);
        const std::string comment = pad ? "# " + std::string(pad, 'c') + "\n" : "";
        const std::string nrrd = "NRRD0004\n" + comment + "type: uchar\ndimension: 3\n" + sizes + "encoding: raw\n\n";
        const std::string mha = "NDims = 3\nComment = " + std::string(pad, 'c') +
                                "\nDimSize = 64 64 32\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
        write_file(t.path("big.nrrd"), concat(text_bytes(nrrd), payload));
        write_file(t.path("big.mha"), concat(text_bytes(mha), payload));
        for (const std::string &path : {t.path("big.nrrd"), t.path("big.mha")}) {
            CAPTURE(path);
            const uint64_t header = path == t.path("big.nrrd") ? nrrd.size() : mha.size();
            const VolumeFile whole = load_volume(path, VolumeOverrides{});
            CHECK(std::memcmp(whole.voxels(), payload.data(), payload.size()) == 0);
            BoxReadStats stats;
            const VolumeFile v = load_volume_box_counted(path, VolumeOverrides{}, {{0, 0, 31}, {64, 64, 32}}, &stats);
            CHECK(std::memcmp(v.voxels(), payload.data() + 31 * 64 * 64, 64 * 64) == 0);
            CHECK(stats.header_bytes >= header);
            // Pieces double from 4 KiB: at most twice the header, and a few KiB
            CHECK(stats.header_bytes <= 2 * header + 4096);
            CHECK(stats.header_bytes < header + 31 * 64 * 64);  // none of the voxels before the box
            CHECK(stats.stored_bytes == 64 * 64);
        }
    }
    write_file(t.path("plain_64x64x32_uint8.raw"), payload);
    BoxReadStats stats;
    load_volume_box_counted(t.path("plain_64x64x32_uint8.raw"), VolumeOverrides{}, {{0, 0, 0}, {1, 1, 1}}, &stats);
    CHECK(stats.header_bytes == 0);
    CHECK(stats.stored_bytes == 1);
}
