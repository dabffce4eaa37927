// What the readers refuse to open or to read whole (issue 14): FIFOs, devices and directories
// where a file is expected (a FIFO would block, /dev/zero never ends), files beyond the caps of
// docs/FORMATS.md "Limits", and names that sniffing must not override. None of these cases may
// hang: a FIFO is created without a writer, so a reader that opened it the ordinary way would
// block here forever (the CTest timeout, not a timing, is what notices).
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/zlib/volume_file.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using hso_tools::VolumeFile;
using hso_tools::VolumeOverrides;

namespace {

std::string load_error(const std::string &path, const VolumeOverrides &o = VolumeOverrides{}) {
    try {
        hso_tools::load_volume(path, o);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "";
}

std::string tf_error(const std::string &path) {
    try {
        hso_tools::load_transfer_function(path);
    } catch (const hso_tools::ToolError &e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string &text, const std::string &fragment) { return text.find(fragment) != std::string::npos; }

void make_fifo(const std::string &path) { REQUIRE(mkfifo(path.c_str(), 0600) == 0); }

// A file of `size` bytes that takes no disk space.
void make_sparse(const std::string &path, uint64_t size) {
    write_text(path, "");
    REQUIRE(truncate(path.c_str(), off_t(size)) == 0);
}

VolumeOverrides dims_8(hso_voxel_type type = HSO_VOXEL_UINT8) {
    VolumeOverrides o;
    o.has_dims = o.has_type = true;
    o.dims[0] = o.dims[1] = o.dims[2] = 8;
    o.type = type;
    return o;
}

const char *kFifo = "not a regular file (a FIFO)";

}  // namespace

TEST_CASE("The file helper refuses what is not a regular file, by its descriptor") {
    TempDir t;
    make_fifo(t.path("fifo"));
    CHECK(contains(load_error(t.path("fifo"), dims_8()), kFifo));
    try {
        hso_tools::open_regular_file(t.path("fifo"));
        FAIL("a FIFO was opened");
    } catch (const hso_tools::ToolError &e) {
        CHECK(contains(e.what(), kFifo));
    }
    CHECK_THROWS_WITH_AS(hso_tools::open_regular_file("/dev/zero"), doctest::Contains("(a character device)"),
                         hso_tools::ToolError);
    CHECK_THROWS_WITH_AS(hso_tools::open_regular_file(t.dir()), doctest::Contains("(a directory)"), hso_tools::ToolError);
    CHECK_THROWS_WITH_AS(hso_tools::check_regular_file(t.path("fifo")), doctest::Contains(kFifo), hso_tools::ToolError);
    write_text(t.path("file"), "12345");
    CHECK(hso_tools::open_regular_file(t.path("file")).size == 5);
    CHECK(hso_tools::check_regular_file(t.path("file")) == 5);
}

TEST_CASE("A FIFO as a volume, a header or a data file is refused, never opened for reading") {
    TempDir t;
    make_fifo(t.path("fifo_8x8x8_uint8.raw"));
    make_fifo(t.path("fifo_8x8x8_uint8.raw.gz"));
    make_fifo(t.path("header.nrrd"));
    make_fifo(t.path("header.mha"));
    make_fifo(t.path("header.nii"));
    make_fifo(t.path("pair.img"));
    for (const char *name : {"fifo_8x8x8_uint8.raw", "fifo_8x8x8_uint8.raw.gz", "header.nrrd", "header.mha", "header.nii"}) {
        INFO(name);
        CHECK(contains(load_error(t.path(name)), kFifo));
    }
    const std::string nrrd = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\n";
    write_text(t.path("raw.nhdr"), nrrd + "encoding: raw\ndata file: fifo_8x8x8_uint8.raw\n");
    write_text(t.path("gzip.nhdr"), nrrd + "encoding: gzip\ndata file: fifo_8x8x8_uint8.raw\n");
    write_text(t.path("text.nhdr"), nrrd + "encoding: text\ndata file: fifo_8x8x8_uint8.raw\n");
    // line skip reads the data file line by line before anything else
    write_text(t.path("skip.nhdr"), nrrd + "encoding: raw\nline skip: 1\ndata file: fifo_8x8x8_uint8.raw\n");
    write_text(t.path("data.mhd"), "NDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\nElementDataFile = fifo_8x8x8_uint8.raw\n");
    NiftiFields f;
    f.magic = "ni1";
    f.vox_offset = 0;
    write_file(t.path("pair.hdr"), nifti_header(f));
    for (const char *name : {"raw.nhdr", "gzip.nhdr", "text.nhdr", "skip.nhdr", "data.mhd", "pair.hdr"}) {
        INFO(name);
        const std::string message = load_error(t.path(name));
        INFO(message);
        CHECK(contains(message, kFifo));
    }
}

TEST_CASE("/dev/zero and directories where a volume file is expected") {
    TempDir t;
    CHECK(contains(load_error("/dev/zero", dims_8()), "not a regular file (a character device)"));
    REQUIRE(symlink("/dev/zero", t.path("zero.nrrd").c_str()) == 0);
    CHECK(contains(load_error(t.path("zero.nrrd")), "not a regular file (a character device)"));
    REQUIRE(mkdir(t.path("dir.raw").c_str(), 0700) == 0);
    write_text(t.path("dir.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: dir.raw\n");
    CHECK(contains(load_error(t.path("dir.nhdr")), "not a regular file (a directory)"));
}

TEST_CASE("An explicit name is never overridden by sniffing the content") {
    TempDir t;
    // Valid raw voxels that begin with the gzip magic, or with a NRRD magic line.
    Bytes gz_like(512, 3);
    gz_like[0] = 0x1f;
    gz_like[1] = 0x8b;
    write_file(t.path("v_8x8x8_uint8.raw"), gz_like);
    const VolumeFile v = hso_tools::load_volume(t.path("v_8x8x8_uint8.raw"), VolumeOverrides{});
    CHECK(v.format == "raw");
    const unsigned char *p = reinterpret_cast<const unsigned char *>(v.voxels());
    CHECK(Bytes(p, p + 512) == gz_like);

    Bytes nrrd_like = text_bytes("NRRD0004\n");
    nrrd_like.resize(512, 9);
    write_file(t.path("nrrd_like.raw"), nrrd_like);
    const VolumeFile n = hso_tools::load_volume(t.path("nrrd_like.raw"), dims_8());
    CHECK(n.format == "raw");
    CHECK(reinterpret_cast<const unsigned char *>(n.voxels())[0] == 'N');

    // .gz means gzip: stored bytes under that name are refused, not read as raw.
    write_file(t.path("stored_8x8x8_uint8.raw.gz"), Bytes(512, 3));
    CHECK(contains(load_error(t.path("stored_8x8x8_uint8.raw.gz")), "corrupt compressed data"));
    // A .nii holding gzip data is not decoded behind its name's back.
    NiftiFields f;
    write_file(t.path("zipped.nii"), gzip_bytes(concat(nifti_header(f), ramp_u8())));
    CHECK(contains(load_error(t.path("zipped.nii")), "not a NIfTI-1 file"));
    // A mismatched raw size that looks like gzip gets a hint.
    write_file(t.path("w_8x8x9_uint8.raw"), gzip_bytes(Bytes(576, 1)));
    CHECK(contains(load_error(t.path("w_8x8x9_uint8.raw")), "name it .gz"));
}

TEST_CASE("Voxel data beyond the memory cap are refused before anything is allocated") {
    TempDir t;
    CHECK(hso_tools::volume_bytes_cap() <= hso_tools::kMaxVolumeBytes);
    CHECK(hso_tools::volume_bytes_cap() > 0);
    CHECK_NOTHROW(hso_tools::check_volume_bytes("x", hso_tools::volume_bytes_cap()));
    CHECK_THROWS_WITH_AS(hso_tools::check_volume_bytes("x", hso_tools::volume_bytes_cap() + 1),
                         doctest::Contains("a volume may take"), hso_tools::ToolError);
    // 65535 x 65535 x 16 uint16: 137 GB, above the 32 GiB cap; the sparse file costs nothing.
    // (--max-voxels lifted to its top: the voxel cap, below, would refuse it first.)
    VolumeOverrides uncapped;
    uncapped.max_voxels = uint64_t(65535) * 65535 * 65535;
    const uint64_t bytes = uint64_t(65535) * 65535 * 16 * 2;
    make_sparse(t.path("huge_65535x65535x16_uint16.raw"), bytes);
    CHECK(contains(load_error(t.path("huge_65535x65535x16_uint16.raw"), uncapped), "a volume may take"));
    CHECK(contains(load_error(t.path("huge_65535x65535x16_uint16.raw")), "more than the 4294967296 a volume may have"));
    make_sparse(t.path("huge.raw"), bytes);
    write_text(t.path("huge.nhdr"), "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 65535 65535 16\nendian: little\n"
                                    "encoding: raw\ndata file: huge.raw\n");
    CHECK(contains(load_error(t.path("huge.nhdr"), uncapped), "a volume may take"));
}

TEST_CASE("Transfer-function files: regular files within the 1 MiB cap only") {
    TempDir t;
    make_fifo(t.path("fifo.tf"));
    CHECK(contains(tf_error(t.path("fifo.tf")), kFifo));
    CHECK(contains(tf_error("/dev/zero"), "not a regular file (a character device)"));
    CHECK(contains(tf_error(t.dir()), "not a regular file (a directory)"));
    CHECK(contains(tf_error(t.path("missing.tf")), "neither a preset"));
    make_sparse(t.path("huge.tf"), uint64_t(4) << 30);
    CHECK(contains(tf_error(t.path("huge.tf")), "more than the 1048576 a transfer-function file may have"));
    // Exactly at the cap is accepted: two points and a comment filling the rest.
    std::string text = "0 0 0 0 0\n255 1 1 1 1\n#";
    text.resize(size_t(hso_tools::kMaxTransferFunctionBytes), 'x');
    write_text(t.path("full.tf"), text);
    CHECK(hso_tools::load_transfer_function(t.path("full.tf")).size() == 2);
    write_text(t.path("over.tf"), text + "x");
    CHECK(contains(tf_error(t.path("over.tf")), "1048577 bytes, more than the 1048576"));
}

// Issue 27: the volume cap is a stated number of voxels (--max-voxels, default 2^32), checked
// by every reader as soon as it knows the dims, before it reads or allocates voxels; a box read
// is capped by the box it holds, not by the whole file.
TEST_CASE("Every reader refuses a volume over --max-voxels before reading its voxels") {
    TempDir t;
    const Bytes ramp = ramp_u8();  // 5 x 4 x 3 = 60 voxels
    write_file(t.path("r_5x4x3_uint8.raw"), ramp);
    write_file(t.path("r_5x4x3_uint8.raw.gz"), gzip_bytes(ramp));
    write_file(t.path("r.nrrd"), concat(text_bytes("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: raw\n\n"), ramp));
    write_file(t.path("r.mha"), concat(text_bytes("ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\n"
                                                  "ElementDataFile = LOCAL\n"), ramp));
    write_file(t.path("r.nii"), concat(nifti_header(NiftiFields{}), ramp));
    VolumeOverrides capped;
    capped.max_voxels = 59;
    VolumeOverrides exact;
    exact.max_voxels = 60;
    for (const char *name : {"r_5x4x3_uint8.raw", "r_5x4x3_uint8.raw.gz", "r.nrrd", "r.mha", "r.nii"}) {
        CAPTURE(name);
        CHECK(contains(load_error(t.path(name), capped), "5x4x3 is 60 voxels, more than the 59 a volume may have"));
        CHECK(load_error(t.path(name), exact).empty());
    }
    VolumeOverrides raw = dims_8();
    raw.max_voxels = 511;
    write_file(t.path("eight.bin"), Bytes(512, 7));
    CHECK(contains(load_error(t.path("eight.bin"), raw), "--max-voxels N raises the limit"));
    // A claim the file cannot hold is told as a lie first (the cap would refuse it too): a
    // 30-byte gzip file named 65535^3.
    write_file(t.path("big_65535x65535x65535_uint8.raw.gz"), gzip_bytes(Bytes(10, 0)));
    CHECK(contains(load_error(t.path("big_65535x65535x65535_uint8.raw.gz")), "cannot hold that much"));
    // A box read holds the box: 2 x 4 x 3 voxels of the file's 60 fit a cap of 24.
    VolumeOverrides box_cap;
    box_cap.max_voxels = 24;
    const hso_tools::VoxelBox box{{0, 0, 0}, {2, 4, 3}};
    CHECK(hso_tools::load_volume_box(t.path("r.nrrd"), box_cap, box).voxel_count() == 24);
    box_cap.max_voxels = 23;
    CHECK_THROWS_WITH_AS(hso_tools::load_volume_box(t.path("r.nrrd"), box_cap, box),
                         doctest::Contains("2x4x3 is 24 voxels"), hso_tools::ToolError);
}
