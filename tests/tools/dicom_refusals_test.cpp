// What the DICOM reader (tools/common/gdcm/dicom_reader.h) refuses, each with its message, on
// series dicom_fixtures.h writes with GDCM: slices that do not make one volume, samples it does
// not read, size claims beyond the files or --max-voxels, non-image objects, non-DICOM and
// damaged files.
#include <doctest/doctest.h>
#include <sys/resource.h>

#include <fstream>
#include <iterator>
#include <string>

#include "common/core/tool_error.h"
#include "common/zlib/volume_formats.h"
#include "dicom_fixtures.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using namespace dicom_fixtures;
using hso_tools::VolumeFile;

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
// resident size of any child so far, from getrusage; the cases run before it, those above and
// dicom_read_test.cpp's, start only small ones).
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
