// The pieces of brick rendering beside the engine (issue 30): the work grid's cell ranges, the
// proxy render that estimates each cell's samples against the engine's own counts, bricks cut
// to equal work, the decoded copy of a compressed payload, and sizes as --max-memory takes them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <dirent.h>
#include <random>
#include <vector>

#include "common/core/brick_layout.h"
#include "common/core/byte_size.h"
#include "common/core/engine_session.h"
#include "common/core/payload_copy.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/core/work_grid.h"
#include "common/zlib/box_source.h"
#include "common/zlib/volume_file.h"
#include "common/zlib/volume_scan.h"
#include "formats/format_fixtures.h"

using namespace hso_tools;
using hso_test::Bytes;
using hso_test::TempDir;

namespace {

// A uint8 volume: a ball with a brighter core, off centre, and sparse noise around it.
VolumeFile ball_volume(uint32_t nx, uint32_t ny, uint32_t nz) {
    VolumeFile v;
    v.dims[0] = nx, v.dims[1] = ny, v.dims[2] = nz;
    v.type = HSO_VOXEL_UINT8;
    v.storage.assign((size_t(nx) * ny * nz + 1) / 2, 0);
    unsigned char *p = reinterpret_cast<unsigned char *>(v.storage.data());
    std::mt19937 rng(5);
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                const double r2 = (x - 0.4 * nx) * (x - 0.4 * nx) + (y - 0.5 * ny) * (y - 0.5 * ny) +
                                  (z - 0.55 * nz) * (z - 0.55 * nz);
                const double r = 0.3 * std::min(nx, std::min(ny, nz));
                unsigned char value = r2 < r * r ? (r2 < 0.2 * r * r ? 240 : 150) : 0;
                if (!value && rng() % 50 == 0) value = 90;
                p[(size_t(z) * ny + y) * nx + x] = value;
            }
    return v;
}

WorkGrid grid_of(const VolumeFile &v) {
    WorkGrid g(v.dims);
    g.add_slices(v.voxels(), v.type, 0, v.dims[2]);
    return g;
}

uint64_t voxels_of(const VoxelBox &b) {
    return uint64_t(b.end[0] - b.first[0]) * (b.end[1] - b.first[1]) * (b.end[2] - b.first[2]);
}

}  // namespace

TEST_CASE("work grid: each cell's range over its voxels and the next cell's first, in any slice order") {
    const uint32_t dims[3] = {37, 29, 23};
    std::vector<int16_t> values(size_t(dims[0]) * dims[1] * dims[2]);
    std::mt19937 rng(3);
    for (int16_t &x : values) x = int16_t(int(rng() % 4000) - 1000);
    WorkGrid whole(dims), parts(dims);
    whole.add_slices(values.data(), HSO_VOXEL_INT16, 0, dims[2]);
    const size_t slice = size_t(dims[0]) * dims[1];
    parts.add_slices(values.data() + 11 * slice, HSO_VOXEL_INT16, 11, 12);  // the second half first
    parts.add_slices(values.data(), HSO_VOXEL_INT16, 0, 11);
    CHECK(whole.lo == parts.lo);
    CHECK(whole.hi == parts.hi);
    REQUIRE(whole.cell == 2);  // small volumes get the octree's leaf
    for (uint32_t cz = 0; cz < whole.cells[2]; ++cz)
        for (uint32_t cy = 0; cy < whole.cells[1]; ++cy)
            for (uint32_t cx = 0; cx < whole.cells[0]; ++cx) {
                const uint32_t c[3] = {cx, cy, cz};
                int lo = 1 << 20, hi = -(1 << 20);
                uint32_t first[3], last[3];
                for (int a = 0; a < 3; ++a) {
                    first[a] = c[a] * whole.cell;
                    last[a] = c[a] + 1 == whole.cells[a] ? dims[a] - 1 : std::min((c[a] + 1) * whole.cell, dims[a] - 1);
                }
                for (uint32_t z = first[2]; z <= last[2]; ++z)
                    for (uint32_t y = first[1]; y <= last[1]; ++y)
                        for (uint32_t x = first[0]; x <= last[0]; ++x) {
                            const int v = values[(size_t(z) * dims[1] + y) * dims[0] + x];
                            lo = std::min(lo, v), hi = std::max(hi, v);
                        }
                const size_t i = (size_t(cz) * whole.cells[1] + cy) * whole.cells[0] + cx;
                CHECK(whole.lo[i] == float(lo));
                CHECK(whole.hi[i] == float(hi));
            }
    float vmin, vmax;
    whole.value_range(&vmin, &vmax);
    CHECK(vmin == float(*std::min_element(values.begin(), values.end())));
    CHECK(vmax == float(*std::max_element(values.begin(), values.end())));
    // Large volumes get coarser cells, at most 2^21 of them.
    const uint32_t big[3] = {4096, 4096, 4096};
    WorkGrid coarse(big);
    CHECK(coarse.cell == 32);
    CHECK(coarse.lo.size() <= (size_t(1) << 21));
    // float32: NaN and infinities have no place in a range.
    const uint32_t tiny[3] = {2, 1, 1};
    const float f[2] = {NAN, INFINITY};
    WorkGrid none(tiny);
    none.add_slices(f, HSO_VOXEL_FLOAT32, 0, 1);
    none.value_range(&vmin, &vmax);
    CHECK(vmin == 0.0f);
    CHECK(vmax == 0.0f);
}

TEST_CASE("work cut: bricks of equal work, tiling the volume, on even voxels") {
    // Long enough that a voxel slice holds well under 1% of a box's work: then every cut is on
    // an even voxel (nearest_cut takes an odd one only to come nearer by more than that).
    const uint32_t dims[3] = {256, 192, 160};
    WorkMap w;
    std::memcpy(w.dims, dims, sizeof dims);
    w.cell = 4;
    for (int a = 0; a < 3; ++a) w.cells[a] = (dims[a] - 1 + w.cell - 1) / w.cell;
    w.weight.assign(size_t(w.cells[0]) * w.cells[1] * w.cells[2], 0.0);
    double total = 0;
    for (uint32_t cz = 0; cz < w.cells[2]; ++cz)
        for (uint32_t cy = 0; cy < w.cells[1]; ++cy)
            for (uint32_t cx = 0; cx < w.cells[0]; ++cx) {
                // The work grows towards one corner (36 times the far one's per voxel).
                const double x = double(1 + cx) * double(1 + cy) * (cx + 1 == w.cells[0] ? 16.0 / 15.0 : 1.0);
                w.weight[(size_t(cz) * w.cells[1] + cy) * w.cells[0] + cx] = x;
                total += x;
            }
    VoxelBox whole{{0, 0, 0}, {dims[0], dims[1], dims[2]}};
    CHECK(w.box_work(whole) == doctest::Approx(total));
    for (uint32_t count : {2u, 3u, 4u, 8u}) {
        CAPTURE(count);
        const BrickLayout by_work = split_volume(dims, count, 2, &w), by_voxels = split_volume(dims, count, 2);
        uint64_t owned = 0;
        double sum = 0, least = HUGE_VAL, most = 0;
        for (const Brick &b : by_work.bricks) {
            owned += voxels_of(b.owned);
            const double x = w.box_work(b.owned);
            sum += x;
            least = std::min(least, x), most = std::max(most, x);
            for (int a = 0; a < 3; ++a) CHECK(b.owned.first[a] % 2 == 0);  // even cuts: the dims allow it
        }
        CHECK(owned == uint64_t(dims[0]) * dims[1] * dims[2]);
        CHECK(sum == doctest::Approx(total));
        CHECK(least / most > 0.9);
        double v_least = HUGE_VAL, v_most = 0;
        for (const Brick &b : by_voxels.bricks) {
            v_least = std::min(v_least, w.box_work(b.owned));
            v_most = std::max(v_most, w.box_work(b.owned));
        }
        CHECK(v_least / v_most < 0.5);  // the voxel cut does not see the corner
    }
    // No work at all: the voxel cut.
    std::fill(w.weight.begin(), w.weight.end(), 0.0);
    const BrickLayout a = split_volume(dims, 4, 2, &w), b = split_volume(dims, 4, 2);
    REQUIRE(a.bricks.size() == b.bricks.size());
    for (size_t i = 0; i < 4; ++i) CHECK(std::memcmp(&a.bricks[i].owned, &b.bricks[i].owned, sizeof(VoxelBox)) == 0);
    WorkMap other = w;
    other.dims[0] = 63;
    CHECK_THROWS_AS(split_volume(dims, 4, 2, &other), ToolError);
}

TEST_CASE("the proxy render counts the engine's lattice points and samples") {
    const VolumeFile v = ball_volume(48, 40, 36);
    const WorkGrid grid = grid_of(v);
    EngineSession session(v, 2, 0, false);
    float lo, hi;
    grid.value_range(&lo, &hi);
    const hso_engine_info info = session.info();
    CHECK(lo == info.value_min);
    CHECK(hi == info.value_max);
    std::vector<std::string> notes;
    const TransferTable table = fit_transfer_function(load_transfer_function("ramp"), lo, hi, "ramp", &notes);
    const hso_transfer_function_desc tf = table.desc();
    check(hso_engine_set_transfer_function(session.get(), &tf), "transfer function");
    const uint32_t w = 64, h = 48;
    std::vector<float> pixels(size_t(w) * h * 4);
    const hso_image image{pixels.data(), w, h, 0, HSO_FORMAT_RGBA32F};
    for (int ortho = 0; ortho < 2; ++ortho)
        for (hso_accelerator accel : {HSO_ACCEL_NONE, HSO_ACCEL_OCTREE}) {
            CAPTURE(ortho);
            CAPTURE(int(accel));
            hso_render_desc rd{};
            rd.camera = orbit_camera(v, 35, 25, 1.5, 30, ortho != 0, 1.0f);
            rd.termination_opacity = 1.0f;
            rd.accelerator = accel;
            hso_render_stats stats;
            check(hso_render(session.get(), &rd, &image, &stats), "render");
            REQUIRE(stats.terminated == 0);  // the estimate foresees no termination here
            const WorkMap work = estimate_work(grid, tf, v, rd, w, h);
            double sum = 0;
            for (double x : work.weight) sum += x;
            // Without an accelerator every lattice point is a sample; with the octree the
            // points in leaves whose range is visible (the grid's cells are the leaves here).
            const double want = double(accel == HSO_ACCEL_NONE ? stats.lattice_points : stats.samples);
            CHECK(sum == doctest::Approx(want).epsilon(0.01));
        }
}

TEST_CASE("a compressed payload decoded once: boxes read from the copy are the gzip file's") {
    TempDir t;
    Bytes raw;
    for (uint32_t i = 0; i < 9 * 7 * 5; ++i) {
        raw.push_back(uint8_t(i * 37));
        raw.push_back(uint8_t(i >> 3));
    }
    const std::string path = t.path("box_9x7x5_uint16.raw.gz");
    hso_test::write_file(path, hso_test::gzip_bytes(raw));
    BoxSource source(path, VolumeOverrides{});
    REQUIRE(source.compressed());
    WorkGrid grid(source.info().dims);
    {
        PayloadCopy copy(t.path(""), source.payload_bytes(), "the test volume", false);
        CHECK(copy.name().empty());  // unlinked at once: nothing left behind, however this ends
        decode_to_copy(&source, &copy, &grid, 9 * 7 * 2 * 2);  // slabs of two slices
        const VoxelBox boxes[] = {{{0, 0, 0}, {9, 7, 5}}, {{2, 1, 1}, {7, 6, 4}}, {{8, 6, 4}, {9, 7, 5}}};
        for (const VoxelBox &b : boxes) {
            BoxReadStats stats;
            const VolumeFile from_copy = source.read(b, &stats);
            const VolumeFile from_gzip = load_volume_box(path, VolumeOverrides{}, b);
            CHECK(stats.decoded_bytes == 0);  // seeks, no decoding
            CHECK(stats.stored_bytes == voxels_of(b) * 2);
            REQUIRE(from_copy.storage.size() == from_gzip.storage.size());
            CHECK(std::memcmp(from_copy.voxels(), from_gzip.voxels(), from_gzip.storage.size() * 2) == 0);
        }
        const VolumeFile whole = load_volume(path, VolumeOverrides{});
        CHECK(grid.lo == grid_of(whole).lo);
        CHECK(grid.hi == grid_of(whole).hi);
    }
    DIR *d = opendir(t.path("").c_str());
    REQUIRE(d);
    int entries = 0;
    while (dirent *e = readdir(d)) entries += std::strncmp(e->d_name, "hso-decoded-", 12) == 0;
    closedir(d);
    CHECK(entries == 0);
}

TEST_CASE("temporary room: refused with the sizes when the directory lacks it") {
    DirectoryRoom room;
    room.free_bytes = uint64_t(100) << 20;
    CHECK_NOTHROW(check_room("/d", room, uint64_t(30) << 20, "x"));
    try {
        check_room("/d", room, uint64_t(200) << 20, "scan.nii.gz (compressed)");
        FAIL("no refusal");
    } catch (const ToolError &e) {
        const std::string m = e.what();
        CHECK(m.find("scan.nii.gz (compressed) needs 200 MiB of temporary disk in /d") != std::string::npos);
        CHECK(m.find("which has 100 MiB free") != std::string::npos);
        CHECK(m.find("--temp-dir") != std::string::npos);
    }
    room.free_bytes = (uint64_t(1) << 30) + (uint64_t(10) << 20);  // the copy fits, the reserve not
    CHECK_THROWS_AS(check_room("/d", room, uint64_t(1) << 30, "x"), ToolError);
    CHECK_THROWS_AS(directory_room("/nonexistent-hso-dir"), ToolError);
}

TEST_CASE("sizes as --max-memory takes them") {
    CHECK(parse_byte_size("512MiB", "--max-memory") == uint64_t(512) << 20);
    CHECK(parse_byte_size("8GiB", "--max-memory") == uint64_t(8) << 30);
    CHECK(parse_byte_size("1.5G", "--max-memory") == uint64_t(3) << 29);
    CHECK(parse_byte_size("300000000", "--max-memory") == 300000000u);
    CHECK(parse_byte_size("64kb", "--max-memory") == 65536u);
    for (const char *bad : {"", "MiB", "-1", "0", "12XB", " 5M", "1e30", "nan"})
        CHECK_THROWS_AS(parse_byte_size(bad, "--max-memory"), UsageError);
    CHECK(byte_size_text(512) == "512 bytes");
    CHECK(byte_size_text(uint64_t(1) << 30) == "1.00 GiB");
    CHECK(byte_size_text(uint64_t(256) << 20) == "256 MiB");
}
