// The DICOM tests' fixtures (dicom_fixtures.h): the data-set writer behind write_dicom(), the CT
// series and its check, and load() / load_error() through the reader.
#include "dicom_fixtures.h"

#include <doctest/doctest.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmWriter.h>
#include <sys/stat.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/core/tool_error.h"
#include "common/gdcm/dicom_reader.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_formats.h"

using namespace hso_test;
using hso_tools::VolumeFile;

namespace dicom_fixtures {

namespace {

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

}  // namespace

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

int16_t ct_stored(int x, int y, int z) { return int16_t(x * 37 - y * 101 + z * 523 - 700); }

std::vector<unsigned char> samples16(const std::vector<int> &values) {
    std::vector<unsigned char> b;
    for (int v : values) {
        b.push_back(uint8_t(unsigned(v) & 0xff));
        b.push_back(uint8_t((unsigned(v) >> 8) & 0xff));
    }
    return b;
}

std::vector<unsigned char> ct_plane(int z, int rows, int cols) {
    std::vector<int> v;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) v.push_back(ct_stored(x, y, z));
    return samples16(v);
}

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

void write_ct_series(const TempDir &dir, const std::string &sub, void (*edit)(int z, Spec *)) {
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

VolumeFile load(const std::string &path, const std::string &series) {
    hso_tools::enable_dicom();
    hso_tools::enable_slice_stacks();
    hso_tools::VolumeOverrides o;
    o.series = series;
    return hso_tools::load_volume(path, o);
}

std::string load_error(const std::string &path, const std::string &series) {
    try {
        load(path, series);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "(no error)";
}

void write_axial_series(const TempDir &dir, const std::function<void(int z, Spec *)> &edit) {
    for (int z = 0; z < 4; ++z) {
        Spec s;
        s.position = "0\\0\\" + std::to_string(2 * z);
        s.sop_instance = "1.2.826.0.1.3680043.9.7777.2." + std::to_string(z);
        s.pixels = ct_plane(z);
        edit(z, &s);
        write_dicom(dir.path("s" + std::to_string(z) + ".dcm"), s);
    }
}

std::string refusal(void (*edit)(int z, Spec *)) {
    TempDir dir;
    write_axial_series(dir, edit);
    return load_error(dir.dir());
}

void write_second_series(const std::string &path_prefix, const std::string &series_uid, const std::string &sop_prefix,
                         const std::string &description) {
    for (int z = 0; z < 2; ++z) {
        Spec s;
        s.series_uid = series_uid;
        s.series_number = "2";
        s.description = description;
        s.position = "0\\0\\" + std::to_string(z);
        s.sop_instance = sop_prefix + std::to_string(z);
        s.pixels = ct_plane(z);
        write_dicom(path_prefix + std::to_string(z) + ".dcm", s);
    }
}

bool contains(const std::string &haystack, const std::string &needle) {
    return haystack.find(needle) != std::string::npos;
}

}  // namespace dicom_fixtures
