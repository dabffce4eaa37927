// The DICOM reader (tools/common/gdcm/dicom_reader.h) reading what it should, voxel for voxel,
// on series dicom_fixtures.h writes with GDCM: CT in HU, sorting by position (not names or
// InstanceNumber), PixelSpacing order, 12-bit MR, 8-bit, multi-frame, Siemens MOSAIC, study
// folders, compressed copies, several series, and rescales that need float32 voxels.
#include <doctest/doctest.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmTrace.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "common/zlib/volume_formats.h"
#include "dicom_fixtures.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using namespace dicom_fixtures;
using hso_tools::VolumeFile;

TEST_CASE("a CT series becomes int16 HU, sorted by position, with PixelSpacing as [y, x]") {
    gdcm::Trace::SetWarning(false);
    TempDir dir;
    write_ct_series(dir);
    write_text(dir.path("README.txt"), "not DICOM\n");
    CHECK(hso_tools::detect_volume_format(dir.dir()) == "dicom");
    const VolumeFile v = load(dir.dir());
    check_ct(v);
    const std::string notes = joined(v.notes);
    CHECK(contains(notes, "1 file that are not DICOM ignored, e.g. README.txt"));
    CHECK(contains(notes, "RescaleIntercept -1024 applied (Hounsfield units)"));
    // Origin is the first slice along the normal (+y): y = -40. The orientation is applied: the
    // direction's columns are the row and column cosines and the normal the slices are sorted by.
    CHECK(contains(notes, "voxel 0 at (-12.5, -40, 30)"));
    INFO(notes);
    CHECK(contains(notes, "z along (0, 1, 0)"));
    REQUIRE(v.orientation.given);
    CHECK(v.orientation.origin[0] == -12.5);
    CHECK(v.orientation.origin[1] == -40.0);
    CHECK(v.orientation.origin[2] == 30.0);
    for (int r = 0; r < 3; ++r) CHECK(v.orientation.direction[r][2] == (r == 1 ? 1.0 : 0.0));
}

TEST_CASE("one slice file and one file with the DICM magic but no .dcm name") {
    TempDir dir;
    Spec s = ct_slice(0);
    write_dicom(dir.path("IMAGE0001"), s);
    CHECK(hso_tools::detect_volume_format(dir.path("IMAGE0001")) == "dicom");
    const VolumeFile v = load(dir.path("IMAGE0001"));
    CHECK(v.dims[2] == 1);
    CHECK(reinterpret_cast<const int16_t *>(v.voxels())[5] == ct_stored(5, 0, 0) - 1024);
}

TEST_CASE("unsigned 16-bit MR with BitsStored 12: the bits above are masked off, uint16") {
    TempDir dir;
    for (int z = 0; z < 3; ++z) {
        Spec s;
        s.sop_class = "1.2.840.10008.5.1.4.1.1.4";
        s.modality = "MR";
        s.slope = "";
        s.intercept = "";
        s.pixel_representation = 0;
        s.bits_stored = 12;
        s.position = "0\\0\\" + std::to_string(3 * z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.3." + std::to_string(z);
        std::vector<int> vals;
        // 0xf000 set above the 12 stored bits: an overlay plane, not part of the value.
        for (int i = 0; i < kCols * kRows; ++i) vals.push_back(0xf000 | ((i * 29 + z * 1000) & 0xfff));
        s.pixels = samples16(vals);
        write_dicom(dir.path("mr" + std::to_string(z) + ".dcm"), s);
    }
    const VolumeFile v = load(dir.dir());
    REQUIRE(v.type == HSO_VOXEL_UINT16);
    CHECK(v.spacing[2] == doctest::Approx(3));
    const uint16_t *vox = reinterpret_cast<const uint16_t *>(v.voxels());
    int wrong = 0;
    for (int z = 0; z < 3; ++z)
        for (int i = 0; i < kCols * kRows; ++i)
            if (vox[z * kCols * kRows + i] != ((i * 29 + z * 1000) & 0xfff)) ++wrong;
    CHECK(wrong == 0);
}

TEST_CASE("8-bit unsigned samples without rescale stay uint8") {
    TempDir dir;
    for (int z = 0; z < 2; ++z) {
        Spec s;
        s.slope = s.intercept = "";
        s.bits_allocated = s.bits_stored = 8;
        s.pixel_representation = 0;
        s.position = "0\\0\\" + std::to_string(z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.4." + std::to_string(z);
        for (int i = 0; i < kCols * kRows; ++i) s.pixels.push_back(uint8_t(i + 100 * z));
        write_dicom(dir.path("u8_" + std::to_string(z) + ".dcm"), s);
    }
    const VolumeFile v = load(dir.dir());
    REQUIRE(v.type == HSO_VOXEL_UINT8);
    const uint8_t *vox = reinterpret_cast<const uint8_t *>(v.voxels());
    CHECK(vox[3] == 3);
    CHECK(vox[kCols * kRows + 7] == uint8_t(107));
}

TEST_CASE("a multi-frame file: frames placed by their per-frame positions") {
    TempDir dir;
    Spec s;
    s.sop_class = "1.2.840.10008.5.1.4.1.1.2.1";  // Enhanced CT
    s.frames = "4";
    // Stored in reverse order along z: frame 0 is the top slice.
    std::vector<unsigned char> pixels;
    for (int f = 0; f < 4; ++f) {
        const int z = 3 - f;
        s.frame_positions.push_back("0\\0\\" + std::to_string(1.25 * z));
        const std::vector<unsigned char> p = ct_plane(z);
        pixels.insert(pixels.end(), p.begin(), p.end());
    }
    s.pixels = pixels;
    write_dicom(dir.path("enhanced.dcm"), s);
    const VolumeFile v = load(dir.path("enhanced.dcm"));
    REQUIRE(v.type == HSO_VOXEL_INT16);
    REQUIRE(v.dims[2] == 4);
    CHECK(v.spacing[2] == doctest::Approx(1.25));
    CHECK(v.spacing[0] == doctest::Approx(0.25));
    const int16_t *vox = reinterpret_cast<const int16_t *>(v.voxels());
    int wrong = 0;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < kCols; ++x)
                if (vox[(size_t(z) * kRows + y) * kCols + x] != ct_stored(x, y, z) - 1024) ++wrong;
    CHECK(wrong == 0);

    // Several frames but one position for all of them: nothing says where each goes.
    Spec flat = s;
    flat.frame_positions.clear();
    write_dicom(dir.path("flat.dcm"), flat);
    CHECK(contains(load_error(dir.path("flat.dcm")), "4 frames but no per-frame positions"));
}

// A Siemens MOSAIC of 3 slices of 8x4 in a 2x2 grid (16x8 stored, the fourth tile empty); the
// stored value of (x, y) in slice k is 1000 k + 10 y + x.
Spec mosaic_spec() {
    Spec s;
    s.sop_class = "1.2.840.10008.5.1.4.1.1.4";
    s.modality = "MR";
    s.slope = s.intercept = "";
    s.pixel_representation = 0;
    s.image_type = "ORIGINAL\\PRIMARY\\M\\ND\\MOSAIC";
    s.position = "-10\\20\\30";
    s.spacing_between = "3";
    std::vector<int> v(size_t(kCols) * kRows, 0);
    for (int k = 0; k < 3; ++k)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 8; ++x) v[size_t((k / 2 * 4 + y) * kCols + k % 2 * 8 + x)] = 1000 * k + 10 * y + x;
    s.pixels = samples16(v);
    return s;
}

// Slice z of the volume holds tile tile_of[z].
void check_mosaic(const VolumeFile &v, const int tile_of[3]) {
    REQUIRE(v.type == HSO_VOXEL_UINT16);
    REQUIRE(v.dims[0] == 8);
    REQUIRE(v.dims[1] == 4);
    REQUIRE(v.dims[2] == 3);
    CHECK(v.spacing[2] == doctest::Approx(3));
    const uint16_t *vox = reinterpret_cast<const uint16_t *>(v.voxels());
    int wrong = 0;
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 8; ++x)
                if (vox[(z * 4 + y) * 8 + x] != 1000 * tile_of[z] + 10 * y + x) ++wrong;
    CHECK(wrong == 0);
    CHECK(contains(joined(v.notes), "Siemens MOSAIC unpacked: 3 slices of 8x4 from a 2x2 grid of tiles"));
}

TEST_CASE("a Siemens MOSAIC is unpacked into its slices, placed from the mosaic's position") {
    TempDir dir;
    // The count in (0019,100A) only, no CSA header: the slices follow the row x column normal.
    Spec s = mosaic_spec();
    s.mosaic_count = 3;
    write_dicom(dir.path("mosaic.dcm"), s);
    const int forward[3] = {0, 1, 2};
    const VolumeFile v = load(dir.path("mosaic.dcm"));
    check_mosaic(v, forward);
    // The first tile's top-left voxel: half the unused width (8 columns x 0.25 mm) and height
    // (4 rows x 0.5 mm) along the rows and columns from the mosaic's position.
    REQUIRE(v.orientation.given);
    CHECK(v.orientation.origin[0] == doctest::Approx(-9));
    CHECK(v.orientation.origin[1] == doctest::Approx(21));
    CHECK(v.orientation.origin[2] == doctest::Approx(30));

    // The CSA header's count and a SliceNormalVector opposite to row x column: tile k lies 3 k
    // mm below tile 0, so the volume's z runs from tile 2 up.
    Spec reversed = mosaic_spec();
    reversed.csa = {{"NumberOfImagesInMosaic", "3"}, {"SliceNormalVector", "0\\0\\-1"}};
    write_dicom(dir.path("reversed.dcm"), reversed);
    const int backward[3] = {2, 1, 0};
    const VolumeFile r = load(dir.path("reversed.dcm"));
    check_mosaic(r, backward);
    CHECK(r.orientation.origin[2] == doctest::Approx(24));

    // A mosaic that does not say how many slices it holds, or whose count does not tile it.
    Spec unknown = mosaic_spec();
    write_dicom(dir.path("unknown.dcm"), unknown);
    CHECK(contains(load_error(dir.path("unknown.dcm")), "a Siemens MOSAIC (ImageType MOSAIC, 16x8) that says neither"));
    Spec odd = mosaic_spec();
    odd.mosaic_count = 10;  // a 4x4 grid: 16 columns split, 8 rows do not split in 4 of 2
    odd.image_type = "ORIGINAL\\PRIMARY\\MOSAIC";
    odd.rows = 6;
    odd.pixels.resize(size_t(kCols) * 6 * 2);
    write_dicom(dir.path("odd.dcm"), odd);
    CHECK(contains(load_error(dir.path("odd.dcm")), "its 10 slices need a 4x4 grid of tiles, which does not divide"));
    Spec sideways = mosaic_spec();
    sideways.csa = {{"NumberOfImagesInMosaic", "3"}, {"SliceNormalVector", "0\\1\\0"}};
    write_dicom(dir.path("sideways.dcm"), sideways);
    CHECK(contains(load_error(dir.path("sideways.dcm")), "is not along the slices' normal"));
}

TEST_CASE("a study folder: series in subfolders are found and listed with their folders") {
    TempDir dir;
    write_ct_series(dir, "study");
    ::mkdir(dir.path("study/CT_2").c_str(), 0755);
    ::mkdir(dir.path("study/CT_2/deeper").c_str(), 0755);
    write_second_series(dir.path("study/CT_2/deeper/s"), "1.2.826.0.1.3680043.9.7777.300", "1.2.826.0.1.3680043.9.7777.6.",
                        "second");
    // Only folders at the top: a DICOM study all the same (not a slice stack).
    ::mkdir(dir.path("top").c_str(), 0755);
    ::rename(dir.path("study").c_str(), dir.path("top/study").c_str());
    CHECK(hso_tools::detect_volume_format(dir.path("top")) == "dicom");
    const std::string e = load_error(dir.path("top"));
    CHECK(contains(e, "2 DICOM series; pick one with --series"));
    CHECK(contains(e, "1: 1.2.826.0.1.3680043.9.7777.100  CT  'test series'  6 slices  16x8  in study/"));
    CHECK(contains(e, "2: 1.2.826.0.1.3680043.9.7777.300  CT  'second'  2 slices  16x8  in study/CT_2/deeper/"));
    check_ct(load(dir.path("top"), "1"));
    CHECK(load(dir.path("top"), "2").dims[2] == 2);
}

TEST_CASE("compressed copies (JPEG-LS, RLE, JPEG 2000 lossless) give the same voxels") {
    TempDir dir;
    write_ct_series(dir, "plain");
    const struct {
        const char *name;
        gdcm::TransferSyntax::TSType ts;
    } syntaxes[] = {{"jpegls", gdcm::TransferSyntax::JPEGLSLossless},
                    {"rle", gdcm::TransferSyntax::RLELossless},
                    {"jpeg2000", gdcm::TransferSyntax::JPEG2000Lossless},
                    {"jpeg", gdcm::TransferSyntax::JPEGLosslessProcess14_1}};
    for (const auto &syntax : syntaxes) {
        const std::string name = syntax.name;
        CAPTURE(name);
        ::mkdir(dir.path(syntax.name).c_str(), 0755);
        for (int i = 0; i < kSlices; ++i) {
            const std::string name = "/IM" + std::to_string(i) + ".dcm";
            gdcm::ImageReader r;
            r.SetFileName((dir.path("plain") + name).c_str());
            REQUIRE(r.Read());
            gdcm::ImageChangeTransferSyntax change;
            change.SetTransferSyntax(syntax.ts);
            change.SetInput(r.GetImage());
            REQUIRE(change.Change());
            gdcm::ImageWriter w;
            w.SetFile(r.GetFile());
            w.SetImage(change.GetOutput());
            w.SetFileName((dir.path(syntax.name) + name).c_str());
            REQUIRE(w.Write());
        }
        const VolumeFile v = load(dir.path(syntax.name));
        check_ct(v);
        // Cut short inside the compressed data: refused, not decoded into made-up samples.
        const std::string last = dir.path(syntax.name) + "/IM0.dcm";
        std::ifstream in(last, std::ios::binary);
        const Bytes whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in.close();
        write_file(last, Bytes(whole.begin(), whole.end() - 40));
        CHECK(load_error(dir.path(syntax.name)) != "(no error)");
    }
}

TEST_CASE("two series in one directory: listed and refused, picked with --series N or UID") {
    TempDir dir;
    write_ct_series(dir);
    write_second_series(dir.path("other"), "1.2.826.0.1.3680043.9.7777.200", "1.2.826.0.1.3680043.9.7777.5.", "scout");
    const std::string e = load_error(dir.dir());
    CHECK(contains(e, "2 DICOM series; pick one with --series"));
    CHECK(contains(e, "1: 1.2.826.0.1.3680043.9.7777.100  CT  'test series'  6 slices  16x8"));
    CHECK(contains(e, "2: 1.2.826.0.1.3680043.9.7777.200  CT  'scout'  2 slices  16x8"));
    check_ct(load(dir.dir(), "1"));
    CHECK(load(dir.dir(), "2").dims[2] == 2);
    CHECK(load(dir.dir(), "1.2.826.0.1.3680043.9.7777.200").dims[2] == 2);
    check_ct(load(dir.dir(), "1.2.826.0.1.3680043.9.7777.100"));
    CHECK(contains(load_error(dir.dir(), "3"), "no series '3'"));
    write_text(dir.path("x.nrrd"), "NRRD0004\n");
    CHECK(contains(load_error(dir.path("x.nrrd"), "1"), "--series is for DICOM series"));
}

// The four-slice axial series read with its rescale changed.
VolumeFile rescaled_series(const std::string &slope, const std::string &intercept) {
    TempDir dir;
    write_axial_series(dir, [&](int, Spec *s) {
        s->slope = slope;
        s->intercept = intercept;
    });
    return load(dir.dir());
}

// Every voxel against slope * stored + intercept computed in double, rounded to float32 once.
int float_mismatches(const VolumeFile &v, double slope, double intercept) {
    const float *vox = reinterpret_cast<const float *>(v.voxels());
    int wrong = 0;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < kCols; ++x)
                if (vox[(size_t(z) * kRows + y) * kCols + x] != float(slope * ct_stored(x, y, z) + intercept)) ++wrong;
    return wrong;
}

TEST_CASE("a non-integral or out-of-range rescale gives float32 voxels: the rescaled values") {
    // Philips MR and PET write slopes like these; before float voxels they were refused.
    for (const auto &c : {std::make_pair("0.5", "-1024"), std::make_pair("1", "-1024.5"),
                          std::make_pair("1.2345678", "3.25")}) {
        CAPTURE(c.first);
        CAPTURE(c.second);
        const VolumeFile v = rescaled_series(c.first, c.second);
        REQUIRE(v.type == HSO_VOXEL_FLOAT32);
        REQUIRE(v.storage.size() == size_t(kCols) * kRows * 4 * 2);
        CHECK(float_mismatches(v, std::stod(c.first), std::stod(c.second)) == 0);
        CHECK(contains(joined(v.notes), std::string("RescaleSlope ") + c.first));
        CHECK(contains(joined(v.notes), "are not integers: float32 voxels"));
    }
    // Integral, but beyond 16 bits: 100 x, 2^62 x and 1e30 x the stored values (the last two
    // overflowed the int64 rescale before, leaving every voxel 0).
    for (const char *slope : {"100", "4611686018427387904", "1e30"}) {
        CAPTURE(slope);
        const VolumeFile v = rescaled_series(slope, "-1024");
        REQUIRE(v.type == HSO_VOXEL_FLOAT32);
        CHECK(float_mismatches(v, std::stod(slope), -1024) == 0);
        CHECK(contains(joined(v.notes), "beyond 16-bit integers: float32 voxels"));
    }
    // 2^62 * stored is exact in float32 (the stored values have fewer than 24 bits) once the
    // intercept is 0; 100 * stored - 1024 too (below 2^24).
    CHECK(contains(joined(rescaled_series("4611686018427387904", "0").notes), "(every value exact)"));
    CHECK(contains(joined(rescaled_series("100", "-1024").notes), "(every value exact)"));
    // Integral and within 16 bits stays integer: stored * 2 + 7 as int16; DS text that only
    // reads as an integer (0.99999999) is the integer it means, never truncated below it.
    const VolumeFile twice = rescaled_series("2", "7");
    CHECK(twice.type == HSO_VOXEL_INT16);
    CHECK(reinterpret_cast<const int16_t *>(twice.voxels())[3] == 2 * ct_stored(3, 0, 0) + 7);
    const VolumeFile almost = rescaled_series("0.99999999", "-1023.9999999");
    REQUIRE(almost.type == HSO_VOXEL_INT16);
    const int16_t *hu = reinterpret_cast<const int16_t *>(almost.voxels());
    int off = 0;
    for (int i = 0; i < kCols * kRows; ++i) off += hu[i] != ct_stored(i % kCols, i / kCols, 0) - 1024;
    CHECK(off == 0);
}
