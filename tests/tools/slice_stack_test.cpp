// Slice stacks read through OpenImageIO: a directory of PNG slices in natural order, a printf
// pattern, 16-bit TIFF, and slices that disagree or are not images.
#include <OpenImageIO/imageio.h>
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <vector>

#include "common/core/tool_error.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_file.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using hso_tools::VolumeFile;

namespace {

// name with its one %d filled in by z.
std::string slice_name(const std::string &pattern, int z) {
    char buf[64];
    std::snprintf(buf, sizeof buf, pattern.c_str(), z);
    return buf;
}

void write_slice(const std::string &path, int w, int h, OIIO::TypeDesc type, const void *pixels) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, 1, type);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(type, pixels));
    REQUIRE(out->close());
}

// A two-channel slice, grey and alpha, written as the values are (not divided by the alpha).
void write_grey_alpha(const std::string &path, int w, int h, const unsigned char *pixels) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, 2, OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, pixels));
    REQUIRE(out->close());
}

std::string load_error(const std::string &path) {
    try {
        hso_tools::load_volume(path, hso_tools::VolumeOverrides{});
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("A directory and a pattern of 8-bit PNG slices give the same volume") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    const Bytes ramp = ramp_u8(6, 5, 11);
    for (int z = 0; z < 11; ++z)  // names sort wrongly as text (s10 < s2): natural order must win
        write_slice(t.path("s" + std::to_string(z) + ".png"), 6, 5, OIIO::TypeDesc::UINT8, &ramp[size_t(z) * 30]);
    write_text(t.path("notes.txt"), "not a slice");
    for (const std::string &path : {t.dir(), t.path("s%d.png")}) {
        INFO(path);
        const VolumeFile v = hso_tools::load_volume(path, hso_tools::VolumeOverrides{});
        CHECK(v.format == "slices");
        CHECK(v.type == HSO_VOXEL_UINT8);
        CHECK(v.dims[0] == 6);
        CHECK(v.dims[1] == 5);
        CHECK(v.dims[2] == 11);
        const unsigned char *p = reinterpret_cast<const unsigned char *>(v.voxels());
        CHECK(Bytes(p, p + ramp.size()) == ramp);
    }
}

TEST_CASE("16-bit TIFF slices from a zero-padded pattern starting at 1") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    std::vector<uint16_t> values;
    for (int i = 0; i < 4 * 3 * 2; ++i) values.push_back(uint16_t(1000 * i + 7));
    for (int z = 0; z < 2; ++z) {
        char name[32];
        std::snprintf(name, sizeof name, "ct_%03d.tif", z + 1);
        write_slice(t.path(name), 4, 3, OIIO::TypeDesc::UINT16, &values[size_t(z) * 12]);
    }
    const VolumeFile v = hso_tools::load_volume(t.path("ct_%03d.tif"), hso_tools::VolumeOverrides{});
    CHECK(v.type == HSO_VOXEL_UINT16);
    CHECK(v.dims[2] == 2);
    CHECK(v.storage == values);
}

TEST_CASE("Inconsistent or unreadable slices give clear errors") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    const Bytes a = ramp_u8(6, 5, 1), b = ramp_u8(5, 5, 1);
    write_slice(t.path("a1.png"), 6, 5, OIIO::TypeDesc::UINT8, a.data());
    write_slice(t.path("a2.png"), 5, 5, OIIO::TypeDesc::UINT8, b.data());
    CHECK(load_error(t.path("a%d.png")).find("slice is 5x5 uint8, but") != std::string::npos);
    write_text(t.path("b0.png"), "this is not a PNG file");
    CHECK(load_error(t.path("b%d.png")).find("cannot read the slice") != std::string::npos);
    CHECK(load_error(t.path("c%d.png")).find("neither") != std::string::npos);
    CHECK(load_error(t.path("c%s.png")).find("only %d") != std::string::npos);
    mkdir(t.path("empty").c_str(), 0700);
    CHECK(load_error(t.path("empty")).find("holds no .png") != std::string::npos);
    rmdir(t.path("empty").c_str());
}

TEST_CASE("Grey+alpha slices give their grey values as stored, not multiplied by the alpha") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    std::vector<unsigned char> pixels;
    for (int i = 0; i < 4 * 3; ++i) {
        pixels.push_back(static_cast<unsigned char>(200 - i));  // grey
        pixels.push_back(static_cast<unsigned char>(i * 20));   // alpha, 0 included
    }
    for (const char *ext : {"png", "tif"}) {
        INFO(ext);
        const std::string name = std::string("ga_%d.") + ext;
        for (int z = 0; z < 2; ++z) write_grey_alpha(t.path(slice_name(name, z)), 4, 3, pixels.data());
        const VolumeFile v = hso_tools::load_volume(t.path(name), hso_tools::VolumeOverrides{});
        REQUIRE(v.dims[2] == 2);
        const unsigned char *p = reinterpret_cast<const unsigned char *>(v.voxels());
        for (int i = 0; i < 4 * 3; ++i) CHECK(int(p[i]) == 200 - i);
        REQUIRE(v.notes.size() == 1);
        CHECK(v.notes[0].find("grey with alpha; the grey values are used as stored") != std::string::npos);
    }
}

TEST_CASE("A multi-page TIFF slice, or a slice whose content denies its name, is refused") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    const Bytes a = ramp_u8(4, 3, 2);
    {
        const std::string path = t.path("pages_0.tif");
        auto out = OIIO::ImageOutput::create(path);
        REQUIRE(out);
        REQUIRE(out->supports("multiimage"));
        OIIO::ImageSpec spec(4, 3, 1, OIIO::TypeDesc::UINT8);
        const OIIO::ImageSpec specs[2] = {spec, spec};
        REQUIRE(out->open(path, 2, specs));
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, a.data()));
        REQUIRE(out->open(path, spec, OIIO::ImageOutput::AppendSubimage));
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, a.data() + 12));
        REQUIRE(out->close());
    }
    CHECK(load_error(t.path("pages_%d.tif")).find("pages_0.tif: holds more than one page") != std::string::npos);
    write_slice(t.path("tiff.tif"), 4, 3, OIIO::TypeDesc::UINT8, a.data());
    REQUIRE(rename(t.path("tiff.tif").c_str(), t.path("misnamed_0.png").c_str()) == 0);
    CHECK(load_error(t.path("misnamed_%d.png")).find("holds tiff data, but its name says png") != std::string::npos);
}

TEST_CASE("A FIFO, /dev/zero or a directory among the slices is refused, never handed to the image reader") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    const Bytes a = ramp_u8(4, 3, 1);
    // A pattern: s_1 is a FIFO between two good slices (it must not end the stack quietly).
    write_slice(t.path("s_0.png"), 4, 3, OIIO::TypeDesc::UINT8, a.data());
    REQUIRE(mkfifo(t.path("s_1.png").c_str(), 0600) == 0);
    write_slice(t.path("s_2.png"), 4, 3, OIIO::TypeDesc::UINT8, a.data());
    CHECK(load_error(t.path("s_%d.png")).find("s_1.png: not a regular file (a FIFO)") != std::string::npos);
    // The same files as a directory.
    CHECK(load_error(t.dir()).find("s_1.png: not a regular file (a FIFO)") != std::string::npos);
    REQUIRE(std::remove(t.path("s_1.png").c_str()) == 0);
    REQUIRE(symlink("/dev/zero", t.path("s_1.png").c_str()) == 0);
    CHECK(load_error(t.dir()).find("s_1.png: not a regular file (a character device)") != std::string::npos);
    CHECK(load_error(t.path("s_%d.png")).find("s_1.png: not a regular file (a character device)") != std::string::npos);
    REQUIRE(std::remove(t.path("s_1.png").c_str()) == 0);
    REQUIRE(mkdir(t.path("s_1.png").c_str(), 0700) == 0);
    CHECK(load_error(t.dir()).find("s_1.png: not a regular file (a directory)") != std::string::npos);
    // A path that says "directory" (a trailing slash) and is a file.
    CHECK(load_error(t.path("s_0.png") + "/").find("not a directory (a regular file)") != std::string::npos);
}
