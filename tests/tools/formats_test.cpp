// Volume file formats through load_volume(): NRRD, MetaImage and NIfTI-1, well-formed files
// (voxels byte for byte, dims, type, spacing, byte order, compression) and malformed ones,
// which must give a clear ToolError naming the problem, never a crash or a huge allocation.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "common/core/slice_list.h"
#include "common/core/tool_error.h"
#include "common/core/volume_statistics.h"
#include "common/zlib/volume_file.h"
#include "common/zlib/volume_formats.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using hso_tools::load_volume;
using hso_tools::VolumeFile;
using hso_tools::VolumeOverrides;

namespace {

VolumeFile load(const std::string &path) { return load_volume(path, VolumeOverrides{}); }

Bytes voxel_bytes(const VolumeFile &v) {
    const unsigned char *p = reinterpret_cast<const unsigned char *>(v.voxels());
    return Bytes(p, p + v.voxel_count() * v.voxel_bytes());
}

// The message of the ToolError that loading `path` throws ("" if none is thrown).
std::string load_error(const std::string &path, const VolumeOverrides &o = VolumeOverrides{}) {
    try {
        load_volume(path, o);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "";
}

#define CHECK_LOAD_FAILS(path, fragment)                                            \
    do {                                                                            \
        const std::string message = load_error(path);                               \
        INFO("message: " << message);                                               \
        CHECK(message.find(fragment) != std::string::npos);                         \
    } while (0)

std::string nrrd_header(const std::string &fields) { return "NRRD0004\n# made by formats_test\n" + fields; }

const std::string kNrrdRamp = "type: uchar\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 0.5 2\n";

std::vector<uint16_t> some_u16(size_t n) {
    std::vector<uint16_t> v;
    for (size_t i = 0; i < n; ++i) v.push_back(uint16_t(1000 + 257 * i));
    return v;
}

}  // namespace

TEST_CASE("NRRD attached raw, gzip and text payloads give the same voxels") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    write_file(t.path("raw.nrrd"), concat(text_bytes(nrrd_header(kNrrdRamp + "encoding: raw\n\n")), ramp));
    write_file(t.path("gz.nrrd"), concat(text_bytes(nrrd_header(kNrrdRamp + "encoding: gzip\n\n")), gzip_bytes(ramp)));
    std::string numbers;
    for (unsigned char b : ramp) numbers += std::to_string(b) + (numbers.size() % 7 ? " " : "\n");
    write_text(t.path("text.nrrd"), nrrd_header(kNrrdRamp + "encoding: text\n\n") + numbers);
    for (const char *name : {"raw.nrrd", "gz.nrrd", "text.nrrd"}) {
        INFO(name);
        const VolumeFile v = load(t.path(name));
        CHECK(v.format == "nrrd");
        CHECK(v.type == HSO_VOXEL_UINT8);
        CHECK(v.dims[0] == 5);
        CHECK(v.dims[1] == 4);
        CHECK(v.dims[2] == 3);
        CHECK(v.spacing[0] == 0.5f);
        CHECK(v.spacing[2] == 2.0f);
        CHECK(voxel_bytes(v) == ramp);
    }
}

TEST_CASE("NRRD detached header: big-endian uint16, space directions, line and byte skip") {
    TempDir t;
    const std::vector<uint16_t> values = some_u16(60);
    write_file(t.path("data.raw"), concat(text_bytes("junk line 1\njunk line 2\nXYZ"), u16_samples(values, true)));
    write_text(t.path("vol.nhdr"), nrrd_header("type: unsigned short\ndimension: 3\nsizes: 5 4 3\n"
                                               "space: left-posterior-superior\n"
                                               "space directions: (0,1.5,0) (2,0,0) (0,0,-3)\n"
                                               "endian: big\nencoding: raw\nline skip: 2\nbyte skip: 3\n"
                                               "data file: data.raw\n"));
    const VolumeFile v = load(t.path("vol.nhdr"));
    CHECK(v.type == HSO_VOXEL_UINT16);
    CHECK(v.spacing[0] == 1.5f);
    CHECK(v.spacing[1] == 2.0f);
    CHECK(v.spacing[2] == 3.0f);
    CHECK(voxel_bytes(v) == u16_samples(values, false));

    // byte skip -1: the voxels are the last bytes of the file.
    write_text(t.path("end.nhdr"), nrrd_header("type: uint16\ndimension: 3\nsizes: 5 4 3\nendian: big\n"
                                               "encoding: raw\nbyte skip: -1\ndata file: data.raw\n"));
    CHECK(voxel_bytes(load(t.path("end.nhdr"))) == u16_samples(values, false));
}

TEST_CASE("NRRD sample types are converted exactly or refused") {
    TempDir t;
    // int8 with negative values becomes int16 with the same values.
    Bytes signed_bytes = {0x80, 0xff, 0x00, 0x01, 0x7f, 0x05};
    write_file(t.path("s8.nrrd"), concat(text_bytes(nrrd_header("type: signed char\ndimension: 3\nsizes: 3 2 1\n"
                                                                "encoding: raw\n\n")), signed_bytes));
    const VolumeFile s8 = load(t.path("s8.nrrd"));
    REQUIRE(s8.type == HSO_VOXEL_INT16);
    const int16_t *s = reinterpret_cast<const int16_t *>(s8.voxels());
    CHECK(s[0] == -128);
    CHECK(s[1] == -1);
    CHECK(s[4] == 127);

    // Floats stay float32, whole-numbered or not (before float32 voxels, whole-numbered ones were
    // held as uint16 and fractions refused), bit for bit.
    const float whole[4] = {0.0f, 7.0f, 40000.0f, 3.0f};
    Bytes fb(16);
    std::memcpy(fb.data(), whole, 16);
    write_file(t.path("f.nrrd"), concat(text_bytes(nrrd_header("type: float\ndimension: 2\nsizes: 2 2\n"
                                                               "endian: little\nencoding: raw\n\n")), fb));
    const VolumeFile f = load(t.path("f.nrrd"));
    CHECK(f.type == HSO_VOXEL_FLOAT32);
    CHECK(f.dims[2] == 1);
    CHECK(std::memcmp(f.voxels(), whole, 16) == 0);

    const float fraction[4] = {0.0f, 0.5f, 1.0f, 2.0f};
    std::memcpy(fb.data(), fraction, 16);
    write_file(t.path("frac.nrrd"), concat(text_bytes(nrrd_header("type: float\ndimension: 2\nsizes: 2 2\n"
                                                                  "endian: little\nencoding: raw\n\n")), fb));
    const VolumeFile frac = load(t.path("frac.nrrd"));
    CHECK(frac.type == HSO_VOXEL_FLOAT32);
    CHECK(std::memcmp(frac.voxels(), fraction, 16) == 0);
    const int32_t wide[4] = {0, 1, 70000, 2};
    std::memcpy(fb.data(), wide, 16);
    write_file(t.path("wide.nrrd"), concat(text_bytes(nrrd_header("type: int\ndimension: 2\nsizes: 2 2\n"
                                                                  "endian: little\nencoding: raw\n\n")), fb));
    CHECK_LOAD_FAILS(t.path("wide.nrrd"), "beyond what 16 bits hold");
}

TEST_CASE("Malformed NRRD headers give clear errors") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    auto attached = [&](const std::string &name, const std::string &fields, const Bytes &payload) {
        write_file(t.path(name), concat(text_bytes(nrrd_header(fields)), payload));
        return t.path(name);
    };
    write_file(t.path("magic.nrrd"), concat(text_bytes("NRRD\n" + kNrrdRamp + "encoding: raw\n\n"), ramp));
    CHECK_LOAD_FAILS(t.path("magic.nrrd"), "not a NRRD file");
    CHECK_LOAD_FAILS(attached("nosizes.nrrd", "type: uchar\ndimension: 3\nencoding: raw\n\n", ramp), "'sizes'");
    CHECK_LOAD_FAILS(attached("count.nrrd", "type: uchar\ndimension: 3\nsizes: 5 4\nencoding: raw\n\n", ramp),
                     "gives 2 numbers");
    CHECK_LOAD_FAILS(attached("zero.nrrd", "type: uchar\ndimension: 3\nsizes: 5 0 3\nencoding: raw\n\n", ramp),
                     "outside 1..65535");
    CHECK_LOAD_FAILS(attached("neg.nrrd", "type: uchar\ndimension: 3\nsizes: 5 -4 3\nencoding: raw\n\n", ramp),
                     "outside 1..65535");
    CHECK_LOAD_FAILS(attached("big.nrrd", "type: uchar\ndimension: 3\nsizes: 5 4 99999999999\nencoding: raw\n\n", ramp),
                     "outside 1..65535");
    CHECK_LOAD_FAILS(attached("word.nrrd", "type: uchar\ndimension: 3\nsizes: 5 4 three\nencoding: raw\n\n", ramp),
                     "not a whole number");
    CHECK_LOAD_FAILS(attached("dim4.nrrd", "type: uchar\ndimension: 4\nsizes: 1 5 4 3\nencoding: raw\n\n", ramp),
                     "dimension: 4");
    CHECK_LOAD_FAILS(attached("type.nrrd", "type: complex\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n\n", ramp),
                     "type 'complex'");
    CHECK_LOAD_FAILS(attached("bz.nrrd", kNrrdRamp + "encoding: bzip2\n\n", ramp), "encoding 'bzip2'");
    CHECK_LOAD_FAILS(attached("endian.nrrd", "type: short\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n\n", ramp),
                     "'endian'");
    CHECK_LOAD_FAILS(attached("twice.nrrd", kNrrdRamp + "type: uchar\nencoding: raw\n\n", ramp), "given twice");
    CHECK_LOAD_FAILS(attached("colon.nrrd", kNrrdRamp + "encoding raw\n\n", ramp), "expected 'field: value'");
    CHECK_LOAD_FAILS(attached("short.nrrd", kNrrdRamp + "encoding: raw\n\n", Bytes(ramp.begin(), ramp.end() - 1)),
                     "truncated");
    CHECK_LOAD_FAILS(attached("spacing.nrrd", kNrrdRamp + "spacings: 1 1\nencoding: raw\n\n", ramp),
                     "field 'spacings' given twice");
    CHECK_LOAD_FAILS(attached("dirs.nrrd", "type: uchar\ndimension: 3\nsizes: 5 4 3\n"
                              "space directions: (1,0,0) (0,x,0) (0,0,1)\nencoding: raw\n\n", ramp), "non-number");
    CHECK_LOAD_FAILS(attached("skip.nrrd", kNrrdRamp + "byte skip: -5\nencoding: raw\n\n", ramp), "'byte skip'");
    // A header that never ends (no blank line, no data file) in a whole small file.
    write_text(t.path("noend.nrrd"), nrrd_header(kNrrdRamp + "encoding: raw\n"));
    CHECK_LOAD_FAILS(t.path("noend.nrrd"), "neither a blank line");
    write_text(t.path("missing.nhdr"), nrrd_header(kNrrdRamp + "encoding: raw\ndata file: nowhere.raw\n"));
    CHECK_LOAD_FAILS(t.path("missing.nhdr"), "nowhere.raw: cannot open");
    write_text(t.path("list.nhdr"), nrrd_header(kNrrdRamp + "encoding: raw\ndata file: LIST\na.raw\n"));
    CHECK_LOAD_FAILS(t.path("list.nhdr"), "only one data file");
    std::string text = "1 2 3 x";
    CHECK_LOAD_FAILS(attached("text.nrrd", kNrrdRamp + "encoding: text\n\n", text_bytes(text)), "too little text");
    CHECK_LOAD_FAILS(attached("text300.nrrd", "type: uchar\ndimension: 2\nsizes: 2 1\nencoding: text\n\n",
                              text_bytes("3 300")), "'300' is not a uint8");
}

TEST_CASE("A lying NRRD header is refused before anything is allocated") {
    TempDir t;
    // 65535^3 uint16 voxels would be 562 TB: the raw check compares with the file size ...
    const std::string huge = "type: uint16\ndimension: 3\nsizes: 65535 65535 65535\nendian: little\n";
    write_file(t.path("huge.nrrd"), concat(text_bytes(nrrd_header(huge + "encoding: raw\n\n")), ramp_u8()));
    CHECK_LOAD_FAILS(t.path("huge.nrrd"), "truncated file, or wrong sizes");
    // ... and the gzip check with what deflate can possibly hold.
    write_file(t.path("huge_gz.nrrd"), concat(text_bytes(nrrd_header(huge + "encoding: gzip\n\n")), gzip_bytes(ramp_u8())));
    CHECK_LOAD_FAILS(t.path("huge_gz.nrrd"), "cannot hold that much");
    // A plausible but false size on a compressed payload: decoding runs dry.
    write_file(t.path("more.nrrd"), concat(text_bytes(nrrd_header("type: uchar\ndimension: 3\nsizes: 50 40 30\n"
                                                                  "encoding: gzip\n\n")), gzip_bytes(ramp_u8())));
    CHECK_LOAD_FAILS(t.path("more.nrrd"), "decodes to 60 bytes");
    Bytes corrupt = gzip_bytes(ramp_u8());
    for (size_t i = 12; i < corrupt.size(); ++i) corrupt[i] ^= 0x5a;
    write_file(t.path("corrupt.nrrd"), concat(text_bytes(nrrd_header(kNrrdRamp + "encoding: gzip\n\n")), corrupt));
    CHECK_LOAD_FAILS(t.path("corrupt.nrrd"), "corrupt compressed data");
}

TEST_CASE("MetaImage .mha, .mhd with a big-endian data file, and zlib-compressed data") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    const std::string head = "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementSpacing = 1 2 3\n";
    write_file(t.path("v.mha"), concat(text_bytes(head + "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n"), ramp));
    VolumeFile v = load(t.path("v.mha"));
    CHECK(v.format == "metaimage");
    CHECK(v.type == HSO_VOXEL_UINT8);
    CHECK(v.spacing[1] == 2.0f);
    CHECK(voxel_bytes(v) == ramp);

    const std::vector<uint16_t> values = some_u16(60);
    write_file(t.path("v.raw"), u16_samples(values, true));
    write_text(t.path("v.mhd"), head + "BinaryData = True\nBinaryDataByteOrderMSB = True\nElementType = MET_USHORT\n"
                                       "ElementDataFile = v.raw\n");
    CHECK(voxel_bytes(load(t.path("v.mhd"))) == u16_samples(values, false));

    write_file(t.path("z.mha"), concat(text_bytes(head + "CompressedData = True\nElementType = MET_UCHAR\n"
                                                         "ElementDataFile = LOCAL\n"), zlib_bytes(ramp)));
    CHECK(voxel_bytes(load(t.path("z.mha"))) == ramp);
}

TEST_CASE("Malformed MetaImage headers give clear errors") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    auto mha = [&](const std::string &name, const std::string &header, const Bytes &payload) {
        write_file(t.path(name), concat(text_bytes(header), payload));
        return t.path(name);
    };
    const std::string dims = "NDims = 3\nDimSize = 5 4 3\n";
    CHECK_LOAD_FAILS(mha("nofile.mha", dims + "ElementType = MET_UCHAR\n", {}), "no ElementDataFile");
    CHECK_LOAD_FAILS(mha("ndims.mha", "NDims = 4\nDimSize = 5 4 3 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", ramp),
                     "NDims = 4");
    CHECK_LOAD_FAILS(mha("count.mha", "NDims = 3\nDimSize = 5 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", ramp),
                     "DimSize gives 2");
    CHECK_LOAD_FAILS(mha("rgb.mha", dims + "ElementNumberOfChannels = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", ramp),
                     "scalar volumes only");
    CHECK_LOAD_FAILS(mha("type.mha", dims + "ElementType = MET_LONG_LONG\nElementDataFile = LOCAL\n", ramp),
                     "MET_LONG_LONG");
    CHECK_LOAD_FAILS(mha("notype.mha", dims + "ElementDataFile = LOCAL\n", ramp), "lacks ElementType");
    CHECK_LOAD_FAILS(mha("line.mha", dims + "garbage line\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", ramp),
                     "expected 'Key = Value'");
    CHECK_LOAD_FAILS(mha("bool.mha", dims + "CompressedData = maybe\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", ramp),
                     "neither True nor False");
    CHECK_LOAD_FAILS(mha("short.mha", dims + "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
                         Bytes(ramp.begin(), ramp.begin() + 10)), "truncated");
    CHECK_LOAD_FAILS(mha("lie.mha", "NDims = 3\nDimSize = 65535 65535 65535\nCompressedData = True\n"
                                    "ElementType = MET_DOUBLE\nElementDataFile = LOCAL\n", zlib_bytes(ramp)),
                     "cannot hold that much");
    CHECK_LOAD_FAILS(mha("list.mhd", dims + "ElementType = MET_UCHAR\nElementDataFile = slice%03d.raw 1 3 1\n", {}),
                     "only one is supported");
}

TEST_CASE("NIfTI-1 .nii, .nii.gz, big-endian and .hdr/.img pairs") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    NiftiFields f;
    f.pixdim[0] = 0.75f;
    f.pixdim[2] = 2.5f;
    write_file(t.path("v.nii"), concat(nifti_header(f), ramp));
    write_file(t.path("v.nii.gz"), gzip_bytes(concat(nifti_header(f), ramp)));
    for (const char *name : {"v.nii", "v.nii.gz"}) {
        INFO(name);
        const VolumeFile v = load(t.path(name));
        CHECK(v.format == "nifti");
        CHECK(v.name == "v");
        CHECK(v.type == HSO_VOXEL_UINT8);
        CHECK(v.spacing[0] == 0.75f);
        CHECK(v.spacing[2] == 2.5f);
        CHECK(voxel_bytes(v) == ramp);
        CHECK(v.notes.empty());
    }
    NiftiFields be;
    be.big_endian = true;
    be.datatype = 4;  // int16
    be.bitpix = 16;
    const std::vector<uint16_t> values = some_u16(60);
    write_file(t.path("be.nii"), concat(nifti_header(be), u16_samples(values, true)));
    const VolumeFile b = load(t.path("be.nii"));
    CHECK(b.type == HSO_VOXEL_INT16);
    CHECK(voxel_bytes(b) == u16_samples(values, false));

    NiftiFields pair;
    pair.magic = "ni1";
    pair.vox_offset = 0;
    write_file(t.path("p.hdr"), nifti_header(pair));
    write_file(t.path("p.img"), ramp);
    CHECK(voxel_bytes(load(t.path("p.hdr"))) == ramp);

    // No extension at all: the header itself says NIfTI.
    write_file(t.path("anonymous"), concat(nifti_header(f), ramp));
    CHECK(load(t.path("anonymous")).format == "nifti");
}

TEST_CASE("NIfTI scl_slope/scl_inter: applied when exact, reported when not") {
    TempDir t;
    NiftiFields f;
    f.datatype = 512;  // uint16 CT stored with an intercept, as scanners write it
    f.bitpix = 16;
    f.slope = 1;
    f.intercept = -1024;
    std::vector<uint16_t> stored;
    for (int i = 0; i < 60; ++i) stored.push_back(uint16_t(i * 60));
    write_file(t.path("ct.nii"), concat(nifti_header(f), u16_samples(stored, false)));
    const VolumeFile ct = load(t.path("ct.nii"));
    REQUIRE(ct.type == HSO_VOXEL_INT16);
    const int16_t *hu = reinterpret_cast<const int16_t *>(ct.voxels());
    CHECK(hu[0] == -1024);
    CHECK(hu[59] == 59 * 60 - 1024);
    REQUIRE(ct.notes.size() == 1);
    CHECK(ct.notes[0].find("applied") != std::string::npos);
    CHECK(ct.notes[0].find("NOT") == std::string::npos);

    // 0.3 * 60 is not a whole number in float arithmetic: the values stay as stored.
    f.slope = 0.3f;
    f.intercept = 0;
    write_file(t.path("third.nii"), concat(nifti_header(f), u16_samples(stored, false)));
    const VolumeFile third = load(t.path("third.nii"));
    CHECK(third.type == HSO_VOXEL_UINT16);
    CHECK(third.storage[1] == 60);  // the stored value, unscaled
    REQUIRE(!third.notes.empty());
    CHECK(third.notes[0].find("NOT applied") != std::string::npos);
}

TEST_CASE("NIfTI scl_slope/scl_inter that are not numbers: no scaling, a refusal or a note") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    NiftiFields f;
    auto nii = [&](const std::string &name, float slope, float inter) {
        f.slope = slope;
        f.intercept = inter;
        write_file(t.path(name), concat(nifti_header(f), ramp));
        return t.path(name);
    };
    const float nan = std::nanf(""), inf = HUGE_VALF;
    // NaN in both (what nibabel writes for unscaled data) and 0 in both: no scaling, no note.
    for (const std::string &path : {nii("nan.nii", nan, nan), nii("zero.nii", 0, 0), nii("zero_nan.nii", 0, nan)}) {
        INFO(path);
        const VolumeFile v = load(path);
        CHECK(voxel_bytes(v) == ramp);
        CHECK(v.notes.empty());
    }
    // A usable slope whose intercept is not a number: incomplete, refused rather than guessed.
    CHECK_LOAD_FAILS(nii("nan_inter.nii", 2, nan), "scl_slope 2 comes with scl_inter nan");
    CHECK_LOAD_FAILS(nii("inf_inter.nii", 2, inf), "scl_slope 2 comes with scl_inter inf");
    CHECK_LOAD_FAILS(nii("inf_slope.nii", inf, 0), "scl_slope is inf");
    CHECK_LOAD_FAILS(nii("minus_inf_slope.nii", -inf, 0), "scl_slope is -inf");
    // An intercept beside a slope that means "none" is not applied, and the note says so.
    const VolumeFile ignored = load(nii("nan_slope.nii", nan, -1024));
    CHECK(voxel_bytes(ignored) == ramp);
    REQUIRE(ignored.notes.size() == 1);
    CHECK(ignored.notes[0].find("scl_inter -1024 is ignored: scl_slope nan means no scaling") != std::string::npos);
}

TEST_CASE("Malformed NIfTI-1 headers give clear errors") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    auto nii = [&](const std::string &name, const NiftiFields &f, const Bytes &payload) {
        write_file(t.path(name), concat(nifti_header(f), payload));
        return t.path(name);
    };
    NiftiFields f;
    f.sizeof_hdr = 123;
    CHECK_LOAD_FAILS(nii("size.nii", f, ramp), "sizeof_hdr is 123");
    f.sizeof_hdr = 540;
    CHECK_LOAD_FAILS(nii("two.nii", f, ramp), "NIfTI-2");
    f = NiftiFields{};
    f.magic = "abc";
    CHECK_LOAD_FAILS(nii("magic.nii", f, ramp), "magic");
    f = NiftiFields{};
    f.rank = 0;
    CHECK_LOAD_FAILS(nii("rank.nii", f, ramp), "dim[0] = 0");
    f = NiftiFields{};
    f.dims[1] = -4;
    CHECK_LOAD_FAILS(nii("neg.nii", f, ramp), "dim[2] -4 is outside");
    f = NiftiFields{};
    f.rank = 4;
    f.dim4 = 2;
    CHECK_LOAD_FAILS(nii("4d.nii", f, ramp), "only 3D volumes");
    f = NiftiFields{};
    f.datatype = 128;  // RGB24
    f.bitpix = 24;
    CHECK_LOAD_FAILS(nii("rgb.nii", f, ramp), "datatype 128");
    f = NiftiFields{};
    f.bitpix = 16;
    CHECK_LOAD_FAILS(nii("bitpix.nii", f, ramp), "bitpix 16 contradicts");
    f = NiftiFields{};
    f.vox_offset = 100;
    CHECK_LOAD_FAILS(nii("inside.nii", f, ramp), "inside the header");
    f.vox_offset = 352.5f;
    CHECK_LOAD_FAILS(nii("frac.nii", f, ramp), "not a whole");
    f.vox_offset = 1e9f;
    CHECK_LOAD_FAILS(nii("far.nii", f, ramp), "truncated");
    f = NiftiFields{};
    CHECK_LOAD_FAILS(nii("short.nii", f, Bytes(ramp.begin(), ramp.begin() + 7)), "truncated");
    f.dims[0] = f.dims[1] = f.dims[2] = 32767;
    f.datatype = 64;
    f.bitpix = 64;
    write_file(t.path("lie.nii.gz"), gzip_bytes(concat(nifti_header(f), ramp)));
    CHECK_LOAD_FAILS(t.path("lie.nii.gz"), "cannot hold that much");
    write_file(t.path("tiny.nii"), Bytes(100, 0));
    CHECK_LOAD_FAILS(t.path("tiny.nii"), "shorter than its 348-byte header");
}

// Each header's index-to-world map becomes the volume's orientation in patient LPS (NIfTI and
// NRRD RAS change the sign of x and y): direction columns of unit length, the origin, the axis
// codes; the voxels stay as stored. A sheared grid is made square with a note.
TEST_CASE("Header orientations become the volume's direction and origin in patient LPS") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    struct Seen {
        std::string codes, notes;
        double origin[3];
        bool given;
        float spacing[3];
    };
    auto seen = [&](const std::string &name) {
        const VolumeFile v = load(t.path(name));
        CHECK(voxel_bytes(v) == ramp);  // stored order either way
        Seen s{axis_codes(v.orientation), "", {0, 0, 0}, v.orientation.given, {v.spacing[0], v.spacing[1], v.spacing[2]}};
        for (const std::string &n : v.notes) s.notes += n + "\n";
        for (int a = 0; a < 3; ++a) {
            s.origin[a] = v.orientation.origin[a];
            double length = 0.0;
            for (int r = 0; r < 3; ++r) length += v.orientation.direction[r][a] * v.orientation.direction[r][a];
            CHECK(std::fabs(length - 1.0) < 1e-12);
        }
        return s;
    };
    auto nrrd = [&](const std::string &name, const std::string &directions, const std::string &extra = "space: RAS\n") {
        write_file(t.path(name), concat(text_bytes(nrrd_header("type: uchar\ndimension: 3\nsizes: 5 4 3\n" + extra +
                                                               "space directions: " + directions +
                                                               "\nencoding: raw\n\n")), ramp));
        return seen(name);
    };
    Seen s = nrrd("scaled.nrrd", "(0.5,0,0) (0,2,0) (0,0,3)");
    CHECK(s.codes == "RAS");
    CHECK((s.spacing[0] == 0.5f && s.spacing[1] == 2.0f && s.spacing[2] == 3.0f));
    CHECK(s.notes.find("index axes point RAS") != std::string::npos);
    CHECK(nrrd("none.nrrd", "(1,0,0) none (0,0,1)").codes == "RAS");
    CHECK(nrrd("flipped.nrrd", "(-1,0,0) (0,1,0) (0,0,1)").codes == "LAS");
    CHECK(nrrd("rotated.nrrd", "(0,1,0) (1,0,0) (0,0,1)").codes == "ARS");
    CHECK(nrrd("lps.nrrd", "(0,1,0) (1,0,0) (0,0,1)", "space: left-posterior-superior\n").codes == "PLS");
    s = nrrd("origin.nrrd", "(1,0,0) (0,1,0) (0,0,1)", "space: RAS\nspace origin: (10,-20.5,30)\n");
    CHECK((s.origin[0] == -10.0 && s.origin[1] == 20.5 && s.origin[2] == 30.0));
    s = nrrd("scanner.nrrd", "(0,1,0) (1,0,0) (0,0,1)", "space: scanner-xyz\n");
    CHECK(s.codes == "PLS");
    CHECK(s.notes.find("names no patient directions") != std::string::npos);
    s = nrrd("oblique.nrrd", "(1,0.01,0) (0,1,0) (0,0,1)");
    CHECK(s.given);
    CHECK(s.notes.find("0.573 degrees off a right angle (a sheared grid); drawn unsheared") != std::string::npos);
    s = nrrd("parallel.nrrd", "(1,0,0) (2,0,0) (0,0,1)");
    CHECK(!s.given);
    CHECK(s.notes.find("has parallel axes") != std::string::npos);
    write_file(t.path("bad_origin.nrrd"),
               concat(text_bytes(nrrd_header("type: uchar\ndimension: 3\nsizes: 5 4 3\nspace: RAS\nspace directions: "
                                             "(1,0,0) (0,1,0) (0,0,1)\nspace origin: (1,2)\nencoding: raw\n\n")),
                      ramp));
    CHECK_LOAD_FAILS(t.path("bad_origin.nrrd"), "'space origin' is not one vector");

    auto mha = [&](const std::string &name, const std::string &fields) {
        write_file(t.path(name), concat(text_bytes("NDims = 3\nDimSize = 5 4 3\n" + fields +
                                                   "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
                                        ramp));
        return seen(name);
    };
    s = mha("identity.mha", "TransformMatrix = 1 0 0 0 1 0 0 0 1\n");
    CHECK((s.given && s.codes == "LPS"));
    s = mha("swapped.mha", "TransformMatrix = 0 1 0 1 0 0 0 0 1\nOffset = 1 2 3\n");
    CHECK(s.codes == "PLS");  // row a of the matrix is where axis a points, as ITK reads it
    CHECK((s.origin[0] == 1.0 && s.origin[1] == 2.0 && s.origin[2] == 3.0));
    s = mha("garbage.mha", "TransformMatrix = RAI\n");
    CHECK((!s.given && s.codes == "LPS"));
    CHECK(s.notes.find("TransformMatrix is not 9 numbers; ignored") != std::string::npos);
    CHECK(!mha("plain.mha", "").given);

    auto nii = [&](const std::string &name, const NiftiFields &f) {
        write_file(t.path(name), concat(nifti_header(f), ramp));
        return seen(name);
    };
    NiftiFields f;
    s = nii("plain.nii", f);  // neither code: method 1, index order is the answer
    CHECK((!s.given && s.notes.empty()));
    f.sform_code = 1;
    f.srow[0][0] = 0.7f;  // scaled, still axis-aligned: RAS
    f.srow[0][3] = 5.0f;
    f.srow[2][3] = -7.5f;
    s = nii("sform_scaled.nii", f);
    CHECK(s.codes == "RAS");
    CHECK(s.spacing[0] == 0.7f);  // the sform's voxel size, not pixdim's 1
    CHECK(s.notes.find("NIfTI sform gives voxel size 0.7 on axis 0, pixdim 1; the sform's is used") != std::string::npos);
    CHECK((s.origin[0] == -5.0 && s.origin[1] == 0.0 && s.origin[2] == -7.5));
    f.srow[0][0] = -0.7f;  // radiological (LAS) storage: x is flipped
    CHECK(nii("sform_flipped.nii", f).codes == "LAS");
    NiftiFields q;
    q.qform_code = 1;
    q.qoffset[0] = 3.0f;
    q.qoffset[1] = 4.0f;
    s = nii("qform_identity.nii", q);
    CHECK(s.codes == "RAS");
    CHECK((s.origin[0] == -3.0 && s.origin[1] == -4.0 && s.origin[2] == 0.0));
    q.qfac = -1;  // the third axis flipped
    CHECK(nii("qform_qfac.nii", q).codes == "RAI");
    q.qfac = 1;
    q.quatern[2] = 0.70710678f;  // 90 degrees about z: x points anterior, y to the left
    CHECK(nii("qform_rotated.nii", q).codes == "ALS");
    q.quatern[2] = 0;
    q.sform_code = 1;  // the sform wins over the qform, as the standard says
    q.srow[1][1] = -1;
    s = nii("both.nii", q);
    CHECK(s.codes == "RPS");
    CHECK(s.notes.find("from the NIfTI sform") != std::string::npos);
}

// Header formats allow data after the voxels, but it usually means wrong sizes or type in the
// header: the voxels load and a note says what was ignored.
TEST_CASE("Data after the voxels a header describes is reported") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    const Bytes junk = text_bytes("1234567");
    auto notes_of = [&](const std::string &name) {
        const VolumeFile v = load(t.path(name));
        CHECK(voxel_bytes(v) == ramp);
        std::string all;
        for (const std::string &n : v.notes) all += n + "\n";
        return all;
    };
    const std::string raw_head = nrrd_header(kNrrdRamp + "encoding: raw\n\n");
    const std::string gz_head = nrrd_header(kNrrdRamp + "encoding: gzip\n\n");
    write_file(t.path("exact.nrrd"), concat(text_bytes(raw_head), ramp));
    CHECK(notes_of("exact.nrrd").empty());
    write_file(t.path("raw.nrrd"), concat(text_bytes(raw_head), concat(ramp, junk)));
    CHECK(notes_of("raw.nrrd").find("holds 7 bytes after the voxels the header describes; ignored") !=
          std::string::npos);
    write_file(t.path("gz_exact.nrrd"), concat(text_bytes(gz_head), gzip_bytes(ramp)));
    CHECK(notes_of("gz_exact.nrrd").empty());
    write_file(t.path("gz_longer.nrrd"), concat(text_bytes(gz_head), gzip_bytes(concat(ramp, junk))));
    CHECK(notes_of("gz_longer.nrrd").find("holds more data after the voxels") != std::string::npos);
    write_file(t.path("gz_appended.nrrd"), concat(text_bytes(gz_head), concat(gzip_bytes(ramp), junk)));
    CHECK(notes_of("gz_appended.nrrd").find("holds more data after the voxels") != std::string::npos);
    write_file(t.path("gz_two.nrrd"), concat(text_bytes(gz_head), concat(gzip_bytes(ramp), gzip_bytes(junk))));
    CHECK(notes_of("gz_two.nrrd").find("holds more data after the voxels") != std::string::npos);

    write_file(t.path("v.mha"), concat(text_bytes("NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\n"
                                                  "ElementDataFile = LOCAL\n"),
                                       concat(ramp, junk)));
    CHECK(notes_of("v.mha").find("7 bytes after the voxels") != std::string::npos);
    write_file(t.path("v.nii"), concat(nifti_header(NiftiFields{}), concat(ramp, junk)));
    CHECK(notes_of("v.nii").find("7 bytes after the voxels") != std::string::npos);
    write_file(t.path("z.nii.gz"), gzip_bytes(concat(nifti_header(NiftiFields{}), concat(ramp, junk))));
    CHECK(notes_of("z.nii.gz").find("more data after the voxels") != std::string::npos);
}

TEST_CASE("Format detection, overrides and slice-stack names") {
    TempDir t;
    const Bytes ramp = ramp_u8();
    write_file(t.path("volume.dat"), concat(text_bytes(nrrd_header(kNrrdRamp + "encoding: raw\n\n")), ramp));
    CHECK(hso_tools::detect_volume_format(t.path("volume.dat")) == "nrrd");
    CHECK(load(t.path("volume.dat")).format == "nrrd");
    VolumeOverrides dims;
    dims.has_dims = true;
    dims.dims[0] = dims.dims[1] = dims.dims[2] = 2;
    CHECK(load_error(t.path("volume.dat"), dims).find("--dims and --type are for headerless raw") != std::string::npos);
    VolumeOverrides spacing;
    spacing.has_spacing = true;
    spacing.spacing[2] = 9;
    CHECK(load_volume(t.path("volume.dat"), spacing).spacing[2] == 9.0f);
    // The raw naming convention still means raw, whatever the first bytes are.
    write_file(t.path("odd_5x4x3_uint8.raw"), concat(text_bytes("NRRD0004\n"), Bytes(51, 1)));
    CHECK(load(t.path("odd_5x4x3_uint8.raw")).format == "raw");

    // Slice stacks need the OpenImageIO reader, which this test program does not switch on.
    CHECK(load_error(t.dir()).find("without the OpenImageIO slice reader") != std::string::npos);
    CHECK(hso_tools::expand_slice_pattern("ct/s_%03d.png", 7) == "ct/s_007.png");
    CHECK(hso_tools::expand_slice_pattern("100%%_%d.tif", 12) == "100%_12.tif");
    CHECK(hso_tools::expand_slice_pattern("%4d.png", 5) == "   5.png");
    CHECK_THROWS_AS(hso_tools::expand_slice_pattern("%s.png", 1), hso_tools::ToolError);
    CHECK_THROWS_AS(hso_tools::expand_slice_pattern("%d_%d.png", 1), hso_tools::ToolError);
    CHECK_THROWS_AS(hso_tools::expand_slice_pattern("plain.png", 1), hso_tools::ToolError);
}

TEST_CASE("Volume statistics are exact") {
    VolumeFile v;
    v.type = HSO_VOXEL_INT16;
    v.dims[0] = 10;
    v.dims[1] = v.dims[2] = 1;
    v.storage.resize(10);
    for (int i = 0; i < 10; ++i) v.storage[size_t(i)] = uint16_t(int16_t(i * 10 - 20));  // -20 .. 70
    const hso_tools::VolumeStatistics s = hso_tools::volume_statistics(v, 4);
    CHECK(s.min == -20);
    CHECK(s.max == 70);
    CHECK(s.mean == doctest::Approx(25.0));
    CHECK(s.zero == 1);
    CHECK(s.p50 == 20);
    CHECK(s.p90 == 60);
    REQUIRE(s.bins.size() == 4);
    uint64_t total = 0;
    for (const auto &b : s.bins) total += b.count;
    CHECK(total == 10);
    CHECK(s.bins.front().lo == -20);
    CHECK(s.bins.back().hi == 70);
}

// float32 voxels pass through every reader as float32, bit for bit (NaN, inf, negative zero
// and subnormals included), in either byte order; float64 is rounded to the nearest float32 and
// says so; a finite float64 beyond the float32 range is refused; a NIfTI slope applies in double.
TEST_CASE("float32 and float64 volumes: NIfTI, NRRD, MetaImage and raw keep float32 values") {
    TempDir t;
    const uint32_t n = 5 * 4 * 3;
    std::vector<float> values(n);
    for (uint32_t i = 0; i < n; ++i) values[i] = float(i) * 0.37f - 9.5f;
    values[3] = NAN;
    values[7] = INFINITY;
    values[11] = -INFINITY;
    values[13] = -0.0f;
    values[17] = 1e-41f;
    values[19] = -3.4e38f;
    Bytes little(4 * n), big(4 * n);
    std::memcpy(little.data(), values.data(), 4 * n);
    for (uint32_t i = 0; i < n; ++i)
        for (int b = 0; b < 4; ++b) big[4 * i + b] = little[4 * i + 3 - b];
    const auto same_floats = [&](const VolumeFile &v) {
        REQUIRE(v.type == HSO_VOXEL_FLOAT32);
        CHECK(v.voxel_count() == n);
        CHECK(voxel_bytes(v) == little);  // bits, so NaN compares too
    };

    NiftiFields f;
    f.datatype = 16;  // float32
    f.bitpix = 32;
    write_file(t.path("f.nii"), concat(nifti_header(f), little));
    same_floats(load(t.path("f.nii")));
    write_file(t.path("f.nii.gz"), gzip_bytes(concat(nifti_header(f), little)));
    same_floats(load(t.path("f.nii.gz")));

    write_file(t.path("f.nrrd"), concat(text_bytes(nrrd_header("type: float\ndimension: 3\nsizes: 5 4 3\n"
                                                               "endian: big\nencoding: raw\n\n")), big));
    same_floats(load(t.path("f.nrrd")));
    const std::string head = "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\n";
    write_file(t.path("f.mha"), concat(text_bytes(head + "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n"), little));
    same_floats(load(t.path("f.mha")));
    write_file(t.path("vol_5x4x3_float32.raw"), little);
    same_floats(load(t.path("vol_5x4x3_float32.raw")));

    // float64: rounded to the nearest float32, with a note.
    std::vector<double> wide(n);
    for (uint32_t i = 0; i < n; ++i) wide[i] = double(i) * 0.1 - 2.0;
    wide[5] = std::nan("");
    Bytes d(8 * n);
    std::memcpy(d.data(), wide.data(), 8 * n);
    write_file(t.path("d.mha"), concat(text_bytes(head + "ElementType = MET_DOUBLE\nElementDataFile = LOCAL\n"), d));
    const VolumeFile dv = load(t.path("d.mha"));
    REQUIRE(dv.type == HSO_VOXEL_FLOAT32);
    const float *dp = reinterpret_cast<const float *>(dv.voxels());
    CHECK(dp[0] == float(wide[0]));
    CHECK(dp[59] == float(wide[59]));
    CHECK(std::isnan(dp[5]));
    bool noted = false;
    for (const std::string &note : dv.notes) noted = noted || note.find("rounded to the nearest float32") != std::string::npos;
    CHECK(noted);
    wide[9] = 1e300;
    std::memcpy(d.data(), wide.data(), 8 * n);
    write_file(t.path("huge.mha"), concat(text_bytes(head + "ElementType = MET_DOUBLE\nElementDataFile = LOCAL\n"), d));
    CHECK_LOAD_FAILS(t.path("huge.mha"), "beyond the float32 range");

    // A NIfTI slope and intercept on float data: applied in double, then rounded; not applied
    // (a note says so) when a scaled value leaves the float32 range (2 * -3.4e38 here).
    f.slope = 2.0f;
    f.intercept = 1.0f;
    write_file(t.path("overflow.nii"), concat(nifti_header(f), little));
    const VolumeFile ov = load(t.path("overflow.nii"));
    same_floats(ov);
    REQUIRE(!ov.notes.empty());
    CHECK(ov.notes[0].find("NOT applied") != std::string::npos);
    values[19] = 1.0f;
    std::memcpy(little.data(), values.data(), 4 * n);
    write_file(t.path("scaled.nii"), concat(nifti_header(f), little));
    const VolumeFile sv = load(t.path("scaled.nii"));
    REQUIRE(sv.type == HSO_VOXEL_FLOAT32);
    const float *sp = reinterpret_cast<const float *>(sv.voxels());
    CHECK(sp[0] == float(2.0 * double(values[0]) + 1.0));
    CHECK(std::isnan(sp[3]));
    CHECK(sp[7] == INFINITY);
}
