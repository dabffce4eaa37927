// The DICOM reader (tools/common/gdcm/dicom_reader.h) on series this test writes itself with
// GDCM's data-set writer, tag by tag, so every header field is exactly what the case needs:
// CT in HU, sorting by position (not names or InstanceNumber), PixelSpacing order, 12-bit MR,
// multi-frame, compressed copies, several series, and each refusal with its message. The CLI
// part runs hso-info and hso-render ($HSO_INFO, $HSO_RENDER) on such a directory.
#include <doctest/doctest.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTrace.h>
#include <gdcmWriter.h>
#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <utility>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/gdcm/dicom_reader.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_file.h"
#include "common/zlib/volume_formats.h"
#include "formats/format_fixtures.h"
#include "support/data_skip.h"

using namespace hso_test;
using hso_tools::VolumeFile;

namespace {

constexpr int kCols = 16, kRows = 8;  // x, y

// One DICOM file's fields; empty strings are left out of the file.
struct Spec {
    std::string sop_class = "1.2.840.10008.5.1.4.1.1.2";  // CT Image Storage
    std::string sop_instance = "1.2.826.0.1.3680043.9.7777.1";
    std::string modality = "CT", description = "test series";
    std::string series_uid = "1.2.826.0.1.3680043.9.7777.100", series_number = "1";
    std::string instance = "1";
    std::string position = "0\\0\\0", orientation = "1\\0\\0\\0\\1\\0";
    std::string pixel_spacing = "0.5\\0.25";
    std::string slope = "1", intercept = "-1024";
    std::string photometric = "MONOCHROME2", frames;
    bool image = true;
    uint16_t rows = kRows, cols = kCols, samples = 1;
    uint16_t bits_allocated = 16, bits_stored = 16, pixel_representation = 1;
    std::vector<unsigned char> pixels;  // little-endian samples
    // Enhanced multi-frame: per-frame positions, shared orientation, spacing and rescale.
    std::vector<std::string> frame_positions;
    // Siemens MOSAIC: ImageType, the slice count in (0019,100A) (0: not written), a CSA image
    // header (0029,1010) of (name, value) elements, SpacingBetweenSlices.
    std::string image_type, spacing_between;
    uint16_t mosaic_count = 0;
    std::vector<std::pair<std::string, std::string>> csa;
};

// A Siemens CSA2 ("SV10") header: per element a 64-byte name, VM, VR, SyngoDT, item count (a
// multiple of 6) and 77, then each item's length (four times, 77 third) and its text padded to
// 4 bytes.
std::string csa_header(const std::vector<std::pair<std::string, std::string>> &elements) {
    std::string out = std::string("SV10\4\3\2\1", 8);
    auto u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i) out += char((v >> (8 * i)) & 0xff);
    };
    u32(uint32_t(elements.size()));
    u32(77);
    for (const auto &e : elements) {
        std::string name = e.first;
        name.resize(64, '\0');
        out += name;
        const bool count = e.first == "NumberOfImagesInMosaic";  // IS (SyngoDT 6), else FD (4)
        std::vector<std::string> items;
        std::istringstream in(e.second);
        for (std::string item; std::getline(in, item, '\\');) items.push_back(item);
        u32(uint32_t(items.size()));
        out += count ? std::string("IS\0\0", 4) : std::string("FD\0\0", 4);
        u32(count ? 6 : 4);
        items.resize((items.size() + 5) / 6 * 6);  // Siemens pads the items to a multiple of 6
        u32(uint32_t(items.size()));
        u32(77);
        for (std::string item : items) {
            if (item.empty()) {
                for (uint32_t v : {0u, 0u, 77u, 0u}) u32(v);
                continue;
            }
            item += '\0';
            const uint32_t len = uint32_t(item.size());
            for (uint32_t v : {len, len, 77u, len}) u32(v);
            item.resize((item.size() + 3) / 4 * 4, '\0');
            out += item;
        }
    }
    return out;
}

void put(gdcm::DataSet &ds, uint16_t g, uint16_t e, gdcm::VR vr, std::string value) {
    if (value.empty()) return;
    if (value.size() % 2) value += vr == gdcm::VR::UI ? '\0' : ' ';
    gdcm::DataElement de(gdcm::Tag(g, e));
    de.SetVR(vr);
    de.SetByteValue(value.data(), uint32_t(value.size()));
    ds.Replace(de);
}

void put_us(gdcm::DataSet &ds, uint16_t g, uint16_t e, uint16_t v) {
    const char b[2] = {char(v & 0xff), char(v >> 8)};
    gdcm::DataElement de(gdcm::Tag(g, e));
    de.SetVR(gdcm::VR::US);
    de.SetByteValue(b, 2);
    ds.Replace(de);
}

// A sequence with one item per data set.
void put_sq(gdcm::DataSet &ds, uint16_t g, uint16_t e, const std::vector<gdcm::DataSet> &items) {
    gdcm::SmartPointer<gdcm::SequenceOfItems> sq = new gdcm::SequenceOfItems();
    sq->SetLengthToUndefined();
    for (const gdcm::DataSet &nested : items) {
        gdcm::Item it;
        it.SetVLToUndefined();
        it.SetNestedDataSet(nested);
        sq->AddItem(it);
    }
    gdcm::DataElement de(gdcm::Tag(g, e));
    de.SetVR(gdcm::VR::SQ);
    de.SetValue(*sq);
    de.SetVLToUndefined();
    ds.Replace(de);
}

gdcm::DataSet one(uint16_t g, uint16_t e, const std::string &value) {
    gdcm::DataSet ds;
    put(ds, g, e, gdcm::VR::DS, value);
    return ds;
}

void write_dicom(const std::string &path, const Spec &s) {
    gdcm::Writer w;
    gdcm::DataSet &ds = w.GetFile().GetDataSet();
    put(ds, 0x0008, 0x0016, gdcm::VR::UI, s.sop_class);
    put(ds, 0x0008, 0x0018, gdcm::VR::UI, s.sop_instance);
    put(ds, 0x0008, 0x0060, gdcm::VR::CS, s.modality);
    put(ds, 0x0008, 0x103e, gdcm::VR::LO, s.description);
    put(ds, 0x0020, 0x000d, gdcm::VR::UI, "1.2.826.0.1.3680043.9.7777.9");
    put(ds, 0x0020, 0x000e, gdcm::VR::UI, s.series_uid);
    put(ds, 0x0020, 0x0011, gdcm::VR::IS, s.series_number);
    put(ds, 0x0020, 0x0013, gdcm::VR::IS, s.instance);
    if (s.image) {
        put_us(ds, 0x0028, 0x0002, s.samples);
        put(ds, 0x0028, 0x0004, gdcm::VR::CS, s.photometric);
        put(ds, 0x0028, 0x0008, gdcm::VR::IS, s.frames);
        put_us(ds, 0x0028, 0x0010, s.rows);
        put_us(ds, 0x0028, 0x0011, s.cols);
        put_us(ds, 0x0028, 0x0100, s.bits_allocated);
        put_us(ds, 0x0028, 0x0101, s.bits_stored);
        put_us(ds, 0x0028, 0x0102, uint16_t(s.bits_stored - 1));
        put_us(ds, 0x0028, 0x0103, s.pixel_representation);
        put(ds, 0x0008, 0x0008, gdcm::VR::CS, s.image_type);
        put(ds, 0x0018, 0x0088, gdcm::VR::DS, s.spacing_between);
        if (s.mosaic_count) {
            put(ds, 0x0019, 0x0010, gdcm::VR::LO, "SIEMENS MR HEADER");
            put_us(ds, 0x0019, 0x100a, s.mosaic_count);
        }
        if (!s.csa.empty()) {
            put(ds, 0x0029, 0x0010, gdcm::VR::LO, "SIEMENS CSA HEADER");
            put(ds, 0x0029, 0x1010, gdcm::VR::OB, csa_header(s.csa));
        }
        if (s.frame_positions.empty()) {
            put(ds, 0x0020, 0x0032, gdcm::VR::DS, s.position);
            put(ds, 0x0020, 0x0037, gdcm::VR::DS, s.orientation);
            put(ds, 0x0028, 0x0030, gdcm::VR::DS, s.pixel_spacing);
            put(ds, 0x0028, 0x1052, gdcm::VR::DS, s.intercept);
            put(ds, 0x0028, 0x1053, gdcm::VR::DS, s.slope);
        } else {
            gdcm::DataSet shared, rescale;
            put_sq(shared, 0x0020, 0x9116, {one(0x0020, 0x0037, s.orientation)});
            put_sq(shared, 0x0028, 0x9110, {one(0x0028, 0x0030, s.pixel_spacing)});
            put(rescale, 0x0028, 0x1052, gdcm::VR::DS, s.intercept);
            put(rescale, 0x0028, 0x1053, gdcm::VR::DS, s.slope);
            put_sq(shared, 0x0028, 0x9145, {rescale});
            std::vector<gdcm::DataSet> per_frame;
            for (const std::string &p : s.frame_positions) {
                gdcm::DataSet f;
                put_sq(f, 0x0020, 0x9113, {one(0x0020, 0x0032, p)});
                per_frame.push_back(f);
            }
            put_sq(ds, 0x5200, 0x9229, {shared});
            put_sq(ds, 0x5200, 0x9230, per_frame);
        }
        gdcm::DataElement px(gdcm::Tag(0x7fe0, 0x0010));
        px.SetVR(s.bits_allocated == 8 ? gdcm::VR::OB : gdcm::VR::OW);
        px.SetByteValue(reinterpret_cast<const char *>(s.pixels.data()), uint32_t(s.pixels.size()));
        ds.Replace(px);
    }
    w.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
    w.SetFileName(path.c_str());
    REQUIRE_MESSAGE(w.Write(), "cannot write " << path);
}

// The stored CT value of voxel (x, y, z): distinct, negative and positive, int16.
int16_t ct_stored(int x, int y, int z) { return int16_t(x * 37 - y * 101 + z * 523 - 700); }

std::vector<unsigned char> samples16(const std::vector<int> &values) {
    std::vector<unsigned char> b;
    for (int v : values) {
        b.push_back(uint8_t(unsigned(v) & 0xff));
        b.push_back(uint8_t((unsigned(v) >> 8) & 0xff));
    }
    return b;
}

std::vector<unsigned char> ct_plane(int z, int rows = kRows, int cols = kCols) {
    std::vector<int> v;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) v.push_back(ct_stored(x, y, z));
    return samples16(v);
}

constexpr int kSlices = 6;
constexpr double kGap = 2.5;

// Slice z of the CT series: coronal (rows run towards -z, so the normal is +y), positions
// 2.5 mm apart along y starting at y = -40.
Spec ct_slice(int z) {
    Spec s;
    s.orientation = "1\\0\\0\\0\\0\\-1";
    char pos[64];
    std::snprintf(pos, sizeof pos, "-12.5\\%g\\30", -40 + kGap * z);
    s.position = pos;
    s.sop_instance = "1.2.826.0.1.3680043.9.7777.1." + std::to_string(z);
    s.pixels = ct_plane(z);
    return s;
}

// The CT series written in shuffled order: file names and InstanceNumbers both disagree with
// the positions, so only sorting by position gives z.
void write_ct_series(const TempDir &dir, const std::string &sub = "", void (*edit)(int z, Spec *) = nullptr) {
    const int order[kSlices] = {3, 0, 5, 1, 4, 2};
    const std::string base = sub.empty() ? dir.dir() : dir.path(sub);
    ::mkdir(base.c_str(), 0755);
    for (int i = 0; i < kSlices; ++i) {
        const int z = order[i];
        Spec s = ct_slice(z);
        s.instance = std::to_string(kSlices - i);
        if (edit) edit(z, &s);
        write_dicom(base + "/IM" + std::to_string(i) + ".dcm", s);
    }
}

void check_ct(const VolumeFile &v) {
    CHECK(v.format == "dicom");
    REQUIRE(v.type == HSO_VOXEL_INT16);
    REQUIRE(v.dims[0] == kCols);
    REQUIRE(v.dims[1] == kRows);
    REQUIRE(v.dims[2] == kSlices);
    // PixelSpacing 0.5\0.25 is [between rows, between columns]: y 0.5, x 0.25.
    CHECK(v.spacing[0] == doctest::Approx(0.25));
    CHECK(v.spacing[1] == doctest::Approx(0.5));
    CHECK(v.spacing[2] == doctest::Approx(kGap));
    const int16_t *vox = reinterpret_cast<const int16_t *>(v.voxels());
    int wrong = 0;
    for (int z = 0; z < kSlices; ++z)
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < kCols; ++x)
                if (vox[(size_t(z) * kRows + y) * kCols + x] != ct_stored(x, y, z) - 1024) ++wrong;
    CHECK(wrong == 0);
}

std::string joined(const std::vector<std::string> &notes) {
    std::string s;
    for (const std::string &n : notes) s += n + "\n";
    return s;
}

VolumeFile load(const std::string &path, const std::string &series = "") {
    hso_tools::enable_dicom();
    hso_tools::enable_slice_stacks();
    hso_tools::VolumeOverrides o;
    o.series = series;
    return hso_tools::load_volume(path, o);
}

std::string load_error(const std::string &path, const std::string &series = "") {
    try {
        load(path, series);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "(no error)";
}

// A four-slice axial series with one field changed by `edit` (slice z).
std::string refusal(void (*edit)(int z, Spec *)) {
    TempDir dir;
    for (int z = 0; z < 4; ++z) {
        Spec s;
        s.position = "0\\0\\" + std::to_string(2 * z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.2." + std::to_string(z);
        s.pixels = ct_plane(z);
        edit(z, &s);
        write_dicom(dir.path("s" + std::to_string(z) + ".dcm"), s);
    }
    return load_error(dir.dir());
}

bool contains(const std::string &haystack, const std::string &needle) {
    return haystack.find(needle) != std::string::npos;
}

}  // namespace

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
    for (int z = 0; z < 2; ++z) {
        Spec s;
        s.series_uid = "1.2.826.0.1.3680043.9.7777.300";
        s.series_number = "2";
        s.description = "second";
        s.position = "0\\0\\" + std::to_string(z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.6." + std::to_string(z);
        s.pixels = ct_plane(z);
        write_dicom(dir.path("study/CT_2/deeper/s" + std::to_string(z) + ".dcm"), s);
    }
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
    for (int z = 0; z < 2; ++z) {
        Spec s;
        s.series_uid = "1.2.826.0.1.3680043.9.7777.200";
        s.series_number = "2";
        s.description = "scout";
        s.position = "0\\0\\" + std::to_string(z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.5." + std::to_string(z);
        s.pixels = ct_plane(z);
        write_dicom(dir.path("other" + std::to_string(z) + ".dcm"), s);
    }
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

TEST_CASE("refused: mixed sizes, orientations, missing or duplicate slices, uneven spacing, tilt") {
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 2) s->cols = kCols / 2, s->pixels = ct_plane(z, kRows, kCols / 2);
                   }),
                   "mixed image sizes"));
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 1) s->orientation = "0\\1\\0\\1\\0\\0";
                   }),
                   "mixed orientations"));
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 3) s->position = "0\\0\\8";  // 0, 2, 4, 8: slice at 6 missing
                   }),
                   "missing slices: a gap of 4 mm"));
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 3) s->position = "0\\0\\6.2";  // a 2.2 mm gap among 2 mm ones
                   }),
                   "uneven slice spacing: 2.2 mm"));
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 3) s->position = "0\\0\\4";
                   }),
                   "two slices at the same position"));
    // Tilted gantry: each slice moves 0.5 mm in y as it moves 2 mm in z.
    CHECK(contains(refusal([](int z, Spec *s) { s->position = "0\\" + std::to_string(0.5 * z) + "\\" + std::to_string(2 * z); }),
                   "gantry tilt"));
    CHECK(contains(refusal([](int z, Spec *s) {
                       if (z == 2) s->pixel_spacing = "0.5\\0.5";
                   }),
                   "mixed PixelSpacing"));
}

TEST_CASE("refused: colour, MONOCHROME1, a zero or overflowing rescale, no position") {
    CHECK(contains(refusal([](int, Spec *s) {
                       s->photometric = "RGB";
                       s->samples = 3;
                       s->bits_allocated = s->bits_stored = 8;
                       s->pixel_representation = 0;
                       s->pixels.assign(kCols * kRows * 3, 7);
                   }),
                   "only greyscale (MONOCHROME2)"));
    CHECK(contains(refusal([](int, Spec *s) { s->photometric = "MONOCHROME1"; }), "MONOCHROME1 (inverted greyscale)"));
    CHECK(contains(refusal([](int, Spec *s) { s->slope = "0"; }), "RescaleSlope 0 (with RescaleIntercept -1024)"));
    // 1e36 times stored values up to ~2300: beyond float32, named by slope and intercept.
    CHECK(contains(refusal([](int, Spec *s) { s->slope = "1e36"; }),
                   "RescaleSlope 1e+36 and RescaleIntercept -1024 map the stored samples to"));
    CHECK(contains(refusal([](int, Spec *s) { s->slope = "1e36"; }), "beyond the float32 range"));
    CHECK(contains(refusal([](int, Spec *s) { s->position = ""; }), "has no ImagePositionPatient"));
    CHECK(contains(refusal([](int, Spec *s) { s->position = "1\\2"; }), "is not three numbers"));
}

// Issue 27: a claim costs nothing until the bytes exist. Two 1 KB files whose Rows and Columns
// claim 16384 x 16384 16-bit slices (512 MiB each, 1 GiB as a volume) are refused before
// anything is allocated for them: the helper process that read them stayed small (the largest
// resident size of any child so far, from getrusage; the cases above start only small ones).
TEST_CASE("size claims: slices larger than their files are refused before allocating") {
    TempDir dir;
    for (int z = 0; z < 2; ++z) {
        Spec s = ct_slice(z);
        s.rows = s.cols = 16384;
        write_dicom(dir.path("claim" + std::to_string(z) + ".dcm"), s);
    }
    CHECK(contains(load_error(dir.dir()), "the file is cut short: its pixel data needs 536870912 bytes, the file holds 256"));
    rusage children{};
    REQUIRE(getrusage(RUSAGE_CHILDREN, &children) == 0);
    CHECK_MESSAGE(children.ru_maxrss < 512 * 1024, "a reader child reached " << children.ru_maxrss << " KiB");
}

// --max-voxels: the series' dims against the cap, before any pixel data is looked at.
TEST_CASE("size claims: a series over --max-voxels is refused") {
    TempDir ct;
    write_ct_series(ct);
    hso_tools::VolumeOverrides o;
    o.max_voxels = kCols * kRows * kSlices - 1;
    std::string e = "(no error)";
    try {
        hso_tools::load_volume(ct.dir(), o);
    } catch (const hso_tools::ToolError &x) {
        e = x.what();
    }
    CHECK(contains(e, "16x8x6 is 768 voxels, more than the 767 a volume may have"));
    o.max_voxels = kCols * kRows * kSlices;
    check_ct(hso_tools::load_volume(ct.dir(), o));
}

// A four-slice axial series (as refusal() writes it) read with its rescale changed.
VolumeFile rescaled_series(const std::string &slope, const std::string &intercept) {
    TempDir dir;
    for (int z = 0; z < 4; ++z) {
        Spec s;
        s.position = "0\\0\\" + std::to_string(2 * z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.2." + std::to_string(z);
        s.pixels = ct_plane(z);
        s.slope = slope;
        s.intercept = intercept;
        write_dicom(dir.path("s" + std::to_string(z) + ".dcm"), s);
    }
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

TEST_CASE("non-image objects only, a non-DICOM .dcm and a corrupt DICM file") {
    TempDir dir;
    Spec sr;
    sr.sop_class = "1.2.840.10008.5.1.4.1.1.88.33";
    sr.modality = "SR";
    sr.image = false;
    write_dicom(dir.path("report.dcm"), sr);
    CHECK(contains(load_error(dir.dir()), "only DICOM objects without an image (SR"));

    TempDir bad;
    write_text(bad.path("junk.dcm"), "this is no DICOM file at all");
    CHECK(contains(load_error(bad.path("junk.dcm")), "not a DICOM Part 10 file"));
    Bytes head(132, 0);
    head[128] = 'D', head[129] = 'I', head[130] = 'C', head[131] = 'M';
    write_file(bad.path("cut"), concat(head, text_bytes("\x02\x00\x10")));
    CHECK(contains(load_error(bad.path("cut")), "no file meta information after the DICM magic"));

    // A good file cut at many lengths and with bytes overwritten: a message each time, never a
    // crash (Debian's GDCM aborts on some damaged files; the reader runs it in a child process).
    Spec s = ct_slice(0);
    write_dicom(bad.path("good.dcm"), s);
    std::ifstream in(bad.path("good.dcm"), std::ios::binary);
    const Bytes good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(good.size() > 400);
    int refused = 0, read = 0, crashed = 0;
    auto probe = [&](const Bytes &b) {
        write_file(bad.path("t.dcm"), b);
        const std::string e = load_error(bad.path("t.dcm"));
        if (e == "(no error)") ++read;
        else ++refused;
        if (contains(e, "GDCM crashed")) ++crashed;
        CHECK_MESSAGE(!contains(e, "outside GDCM"), e);
        CHECK(!e.empty());
    };
    // Cut short, a file is never read: its pixels would be partly made up.
    for (size_t len = 0; len < good.size(); len += 23) {
        const int before = read;
        probe(Bytes(good.begin(), good.begin() + long(len)));
        CHECK_MESSAGE(read == before, "a file cut to " << len << " of " << good.size() << " bytes was read");
    }
    for (size_t at = 128; at < 520 && at < good.size(); at += 5) {
        Bytes b = good;
        b[at] ^= 0xff;
        probe(b);
    }
    CHECK(refused > 0);
    MESSAGE(refused << " damaged files refused (" << crashed << " of them by crashing GDCM), " << read << " read");
}

namespace {

// Descriptors open in this process (the listing's own included, the same each time).
size_t open_fds() {
    size_t n = 0;
    if (DIR *d = opendir("/proc/self/fd")) {
        while (readdir(d)) ++n;
        closedir(d);
    }
    return n;
}

struct StopReading : std::runtime_error {
    StopReading() : std::runtime_error("stop") {}
};

}  // namespace

// GDCM runs in hso-dicom-reader (tools/common/core/dicom_child.h), started per load: the
// options reach it, progress comes back, an exception from the progress callback kills and
// reaps it, nothing is left behind, and without the helper the message says what is missing.
TEST_CASE("the reader's helper process: options, progress, no zombie or descriptor left, found or named") {
    TempDir dir;
    write_ct_series(dir);
    hso_tools::enable_dicom();
    const size_t fds_before = open_fds();

    hso_tools::VolumeOverrides o;
    o.has_spacing = true;
    o.spacing[0] = 0.1f, o.spacing[1] = 3.3f, o.spacing[2] = 7.77f;
    const VolumeFile v = hso_tools::load_volume(dir.dir(), o);
    CHECK(v.spacing[0] == 0.1f);  // exactly: the overrides are passed as hexadecimal floats
    CHECK(v.spacing[1] == 3.3f);
    CHECK(v.spacing[2] == 7.77f);
    o.has_dims = true;
    o.dims[0] = o.dims[1] = o.dims[2] = 4;
    bool usage = false;
    try {
        hso_tools::load_volume(dir.dir(), o);
    } catch (const hso_tools::UsageError &e) {
        usage = contains(e.what(), "--dims and --type are for headerless raw files");
    }
    CHECK(usage);

    std::vector<double> seen;
    hso_tools::load_volume(
        dir.dir(), hso_tools::VolumeOverrides{},
        [](double f, void *user) { static_cast<std::vector<double> *>(user)->push_back(f); }, &seen);
    REQUIRE(!seen.empty());
    CHECK(seen.back() == doctest::Approx(1.0));
    CHECK_THROWS_AS(hso_tools::load_volume(dir.dir(), hso_tools::VolumeOverrides{},
                                           [](double, void *) { throw StopReading(); }, nullptr),
                    StopReading);

    // Every helper was reaped (this process has no child left) and no descriptor leaked.
    errno = 0;
    const pid_t left = ::waitpid(-1, nullptr, WNOHANG);
    const int wait_errno = errno;  // before a CHECK's reporting changes it
    CHECK(left == -1);
    CHECK(wait_errno == ECHILD);
    CHECK(open_fds() == fds_before);

    const char *env = std::getenv("HSO_DICOM_READER");
    const std::string saved = env ? env : "";
    ::setenv("HSO_DICOM_READER", "/nonexistent/hso-dicom-reader", 1);
    CHECK(contains(load_error(dir.dir()), "HSO_DICOM_READER=/nonexistent/hso-dicom-reader is not an executable file"));
    ::unsetenv("HSO_DICOM_READER");
    // Not beside this test executable (tests/), so only an installed one is found.
    const std::string e = load_error(dir.dir());
    if (env) ::setenv("HSO_DICOM_READER", saved.c_str(), 1);
    if (e != "(no error)") {
        CHECK(contains(e, "cannot find hso-dicom-reader (the DICOM reader's helper) next to "));
        CHECK(contains(e, "; reinstall hso"));
    }
}

TEST_CASE("DICOM slices through the OpenImageIO slice pattern are refused, with or without the reader") {
    TempDir dir;
    for (int z = 0; z < 2; ++z) {
        Spec s = ct_slice(z);
        write_dicom(dir.path("IM" + std::to_string(z) + ".dcm"), s);
    }
    const std::string pattern = dir.path("IM%d.dcm");
    CHECK(hso_tools::detect_volume_format(pattern) == "slices");
    CHECK(contains(load_error(pattern), "a DICOM file; DICOM slices are not read as images"));
    CHECK(contains(load_error(pattern), "give the directory"));
    // A build without GDCM: the directory and the pattern both say how to get the reader.
    hso_tools::enable_slice_stacks();
    hso_tools::set_dicom_loader(nullptr);
    hso_tools::VolumeOverrides o;
    for (const std::string &p : {pattern, dir.dir(), dir.path("IM0.dcm")}) {
        CAPTURE(p);
        std::string e;
        try {
            hso_tools::load_volume(p, o);
        } catch (const hso_tools::ToolError &err) {
            e = err.what();
        }
        CHECK(contains(e, "this build has no DICOM reader: install libgdcm-dev and rebuild"));
    }
    hso_tools::enable_dicom();
}

namespace {

// Runs a command line; returns its exit status and puts stdout+stderr into *out.
int run(const std::string &command, std::string *out) {
    const std::string log = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/hso_dicom_cli_" +
                            std::to_string(::getpid()) + ".log";
    const int status = std::system((command + " > " + log + " 2>&1").c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
    std::remove(log.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("hso-info lists and picks series, hso-render renders a DICOM directory") {
    const char *info = std::getenv("HSO_INFO");
    const char *render = std::getenv("HSO_RENDER");
    if (!info || !render) {
        hso_test::skip_for_missing_data("HSO_INFO / HSO_RENDER not set; the command-line part is skipped");
        return;
    }
    TempDir dir;
    write_ct_series(dir, "ct");
    std::string out;
    REQUIRE(run(std::string(info) + " " + dir.path("ct"), &out) == 0);
    CHECK(contains(out, "16 x 8 x 6"));
    CHECK(contains(out, "int16"));
    CHECK(contains(out, "orientation from the DICOM ImageOrientationPatient and ImagePositionPatient (patient LPS)"));
    REQUIRE(run(std::string(render) + " " + dir.path("ct") + " --size 32x32 -o " + dir.path("ct.png"), &out) == 0);
    struct stat st;
    CHECK(::stat(dir.path("ct.png").c_str(), &st) == 0);
    CHECK(st.st_size > 0);

    for (int z = 0; z < 2; ++z) {
        Spec s;
        s.series_uid = "1.2.826.0.1.3680043.9.7777.200";
        s.series_number = "2";
        s.position = "0\\0\\" + std::to_string(z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.6." + std::to_string(z);
        s.pixels = ct_plane(z);
        write_dicom(dir.path("ct/other" + std::to_string(z) + ".dcm"), s);
    }
    CHECK(run(std::string(info) + " " + dir.path("ct"), &out) != 0);
    CHECK(contains(out, "2 DICOM series"));
    REQUIRE(run(std::string(info) + " " + dir.path("ct") + " --series 2", &out) == 0);
    CHECK(contains(out, "16 x 8 x 2"));
    REQUIRE(run(std::string(render) + " " + dir.path("ct") + " --series 1.2.826.0.1.3680043.9.7777.100 --size 32x32 -o " +
                    dir.path("ct1.png"),
                &out) == 0);
    CHECK(run(std::string(render) + " " + dir.path("ct/IM%d.dcm") + " --size 32x32 -o " + dir.path("p.png"), &out) != 0);
    CHECK(contains(out, "DICOM slices are not read as images"));
}
