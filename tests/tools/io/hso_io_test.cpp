// libhso_io (hso_io.h) against the tools it wraps: every reader gives what load_volume gives, a
// bad file the message hso-render prints, the presets hso-render lists, the camera
// orbit_camera builds bit for bit, and a render through the C layer hso-render's very PNG.
// usage: hso_io_tests (HSO_RENDER names the hso-render to compare with)
#include "hso/hso_io.h"

#include <OpenImageIO/imageio.h>
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "common/core/engine_session.h"
#include "common/core/render_options.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/oiio/image_file.h"
#include "common/oiio/slice_stack_reader.h"
#include "common/zlib/volume_file.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using hso_tools::VolumeFile;

namespace {

const Bytes kRamp = ramp_u8();  // 5x4x3

// The NRRD header of the 5x4x3 ramp, with spacing (1, 2, 3).
std::string nrrd_ramp(const std::string &encoding) {
    return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nspacings: 1 2 3\nencoding: " +
           encoding + "\n\n";
}

// A 20x16x12 uint8 ball (value 200 inside, rising towards the centre) as an attached NRRD.
std::string write_ball(const TempDir &t, const std::string &name) {
    Bytes voxels;
    for (int z = 0; z < 12; ++z)
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 20; ++x) {
                const double r2 =
                    (x - 10.0) * (x - 10.0) + (y - 8.0) * (y - 8.0) + (z - 6.0) * (z - 6.0);
                voxels.push_back(r2 < 30 ? static_cast<unsigned char>(200 + (30 - r2)) : 0);
            }
    write_file(t.path(name),
               concat(text_bytes("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 20 16 12\n"
                                 "spacings: 1 1 1.25\nencoding: raw\n\n"),
                      voxels));
    return t.path(name);
}

std::string hso_render_path() {
    const char *p = std::getenv("HSO_RENDER");
    REQUIRE_MESSAGE(p, "set HSO_RENDER to the hso-render to compare with");
    return p;
}

std::string quoted(const std::string &s) {
    return "'" + s + "'";
}

// Runs a shell command and returns its stdout (stderr when `errors`), and its exit status.
std::string run(const std::string &command, int *status, bool errors = false) {
    const std::string line = errors ? command + " 2>&1 >/dev/null" : command + " 2>/dev/null";
    FILE *p = popen(line.c_str(), "r");
    REQUIRE(p);
    std::string out;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    *status = pclose(p);
    return out;
}

Bytes read_bytes(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(f), {});
}

std::string read_error(const std::string &path, hso_io_status *status) {
    char error[HSO_IO_ERROR_SIZE];
    hso_io_volume *v = reinterpret_cast<hso_io_volume *>(1);
    *status = hso_io_read_volume(path.c_str(), nullptr, &v, error, sizeof error);
    CHECK(v == nullptr);
    return error;
}

// The C layer's volume equals the C++ reader's, field for field and byte for byte.
void check_same_volume(const std::string &path, const hso_io_read_options *options = nullptr,
                       const hso_tools::VolumeOverrides &overrides = {}) {
    CAPTURE(path);
    const VolumeFile want = hso_tools::load_volume(path, overrides);
    char error[HSO_IO_ERROR_SIZE];
    hso_io_volume *got = nullptr;
    REQUIRE_MESSAGE(
        hso_io_read_volume(path.c_str(), options, &got, error, sizeof error) == HSO_IO_OK, error);
    CHECK(std::string(got->path) == want.path);
    CHECK(std::string(got->name) == want.name);
    CHECK(std::string(got->format) == want.format);
    CHECK(got->type == want.type);
    CHECK(std::memcmp(got->dims, want.dims, sizeof want.dims) == 0);
    CHECK(std::memcmp(got->spacing, want.spacing, sizeof want.spacing) == 0);
    REQUIRE(got->size_bytes == want.voxel_count() * want.voxel_bytes());
    CHECK(std::memcmp(got->voxels, want.voxels(), got->size_bytes) == 0);
    CHECK(reinterpret_cast<uintptr_t>(got->voxels) % want.voxel_bytes() == 0);
    REQUIRE(got->note_count == want.notes.size());
    for (uint32_t i = 0; i < got->note_count; ++i)
        CHECK(std::string(got->notes[i]) == want.notes[i]);
    hso_volume_desc desc;
    REQUIRE(hso_io_volume_describe(got, &desc) == HSO_IO_OK);
    CHECK(desc.voxels == got->voxels);
    CHECK(desc.type == want.type);
    CHECK(desc.dims[2] == want.dims[2]);
    CHECK(desc.spacing[2] == want.spacing[2]);
    hso_io_volume_free(got);
}

void write_png_slice(const std::string &path, int w, int h, const unsigned char *pixels) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::UINT8);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, pixels));
    REQUIRE(out->close());
}

}  // namespace

TEST_CASE("every reader: the C layer's volume is load_volume's, notes included") {
    hso_tools::enable_slice_stacks();
    TempDir t;
    write_file(t.path("raw.nrrd"), concat(text_bytes(nrrd_ramp("raw")), kRamp));
    write_file(t.path("gz.nrrd"), concat(text_bytes(nrrd_ramp("gzip")), gzip_bytes(kRamp)));
    write_file(
        t.path("v.mha"),
        concat(
            text_bytes("ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementSpacing = 1 2 3\n"
                       "CompressedData = True\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
            zlib_bytes(kRamp)));
    // NIfTI with an intercept: int16 Hounsfield units and a note saying it was applied.
    NiftiFields f;
    f.datatype = 512;
    f.bitpix = 16;
    f.slope = 1;
    f.intercept = -1024;
    f.pixdim[2] = 2.5f;
    std::vector<uint16_t> stored;
    for (int i = 0; i < 60; ++i) stored.push_back(uint16_t(i * 60));
    write_file(t.path("ct.nii.gz"),
               gzip_bytes(concat(nifti_header(f), u16_samples(stored, false))));
    write_file(t.path("ramp_5x4x3_uint8.raw"), kRamp);
    write_file(t.path("ramp_5x4x3_uint8.raw.gz"), gzip_bytes(kRamp));
    mkdir(t.path("slices").c_str(), 0700);
    for (int z = 0; z < 3; ++z)
        write_png_slice(t.path("slices/s" + std::to_string(z) + ".png"), 5, 4, &kRamp[z * 20]);

    for (const char *name : {"raw.nrrd", "gz.nrrd", "v.mha", "ct.nii.gz", "ramp_5x4x3_uint8.raw",
                             "ramp_5x4x3_uint8.raw.gz", "slices"})
        check_same_volume(t.path(name));

    // The NIfTI note is really there (so the comparison above compared something).
    hso_io_volume *ct = nullptr;
    REQUIRE(hso_io_read_volume(t.path("ct.nii.gz").c_str(), nullptr, &ct, nullptr, 0) == HSO_IO_OK);
    CHECK(ct->type == HSO_VOXEL_INT16);
    CHECK(ct->note_count == 1);
    CHECK(ct->spacing[2] == 2.5f);
    hso_io_volume_free(ct);

    // Options are the tools' --dims/--type/--spacing.
    write_file(t.path("anonymous.bin"), u16_samples(stored, false));
    hso_io_read_options o{};
    o.dims[0] = 3, o.dims[1] = 4, o.dims[2] = 5;
    o.type = HSO_VOXEL_UINT16;
    o.spacing[0] = o.spacing[1] = 1, o.spacing[2] = 0.5f;
    hso_tools::VolumeOverrides ov;
    ov.has_dims = ov.has_type = ov.has_spacing = true;
    ov.dims[0] = 3, ov.dims[1] = 4, ov.dims[2] = 5;
    ov.type = HSO_VOXEL_UINT16;
    ov.spacing[0] = ov.spacing[1] = 1, ov.spacing[2] = 0.5f;
    check_same_volume(t.path("anonymous.bin"), &o, ov);
}

TEST_CASE("a bad volume: the status and the message hso-render prints") {
    TempDir t;
    write_text(t.path("bad.nrrd"),
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16\nencoding: raw\n\n");
    write_file(t.path("short.nrrd"),
               concat(text_bytes(nrrd_ramp("raw")), Bytes(kRamp.begin(), kRamp.begin() + 50)));
    for (const char *name : {"bad.nrrd", "short.nrrd", "missing.nii.gz", "anonymous.bin"}) {
        CAPTURE(name);
        if (std::string(name) == "anonymous.bin") write_file(t.path(name), kRamp);
        hso_io_status status;
        const std::string message = read_error(t.path(name), &status);
        int exit_status;
        const std::string printed =
            run(quoted(hso_render_path()) + " " + quoted(t.path(name)) + " --quiet", &exit_status,
                true);
        CHECK(printed == "hso-render: " + message + "\n");
        // hso-render exits 2 for usage errors (a raw file without dims), 1 for bad files.
        const int exit_code = WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
        CHECK(status == (exit_code == 2 ? HSO_IO_ERROR_INVALID_ARGUMENT : HSO_IO_ERROR_INPUT));
        CHECK(!message.empty());
    }
    // The message is cut to the buffer and stays terminated.
    char tiny[8];
    hso_io_volume *v = nullptr;
    CHECK(hso_io_read_volume(t.path("bad.nrrd").c_str(), nullptr, &v, tiny, sizeof tiny) ==
          HSO_IO_ERROR_INPUT);
    CHECK(std::strlen(tiny) == 7);
    CHECK(hso_io_read_volume(nullptr, nullptr, &v, nullptr, 0) == HSO_IO_ERROR_NULL_POINTER);
    hso_io_read_options o{};
    o.dims[0] = 5;  // only one of three
    CHECK(hso_io_read_volume(t.path("anonymous.bin").c_str(), &o, &v, nullptr, 0) ==
          HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(v == nullptr);
    hso_io_volume_free(nullptr);
    hso_io_transfer_table_free(nullptr);
}

TEST_CASE("presets: hso-render --list-presets, in order") {
    const auto &want = hso_tools::presets();
    REQUIRE(hso_io_preset_count() == want.size());
    std::string listed;
    for (uint32_t i = 0; i < hso_io_preset_count(); ++i) {
        CHECK(std::string(hso_io_preset_name(i)) == want[i].name);
        CHECK(std::string(hso_io_preset_description(i)) == want[i].description);
        CHECK(std::string(hso_io_preset_suits(i)) == want[i].suits);
        char line[512];
        std::snprintf(line, sizeof line, "%-14s %-24s %s\n", hso_io_preset_name(i), hso_io_preset_suits(i),
                      hso_io_preset_description(i));
        listed += line;
    }
    CHECK(hso_io_preset_name(hso_io_preset_count()) == nullptr);
    CHECK(hso_io_preset_description(hso_io_preset_count()) == nullptr);
    CHECK(hso_io_preset_suits(hso_io_preset_count()) == nullptr);
    // hso-render's list: a header line, the presets as the library lists them, then the colormaps.
    int status;
    const std::string printed = run(quoted(hso_render_path()) + " --list-presets", &status);
    const size_t rows = printed.find('\n') + 1;
    CHECK(printed.substr(0, rows) == "preset         for                      shows\n");
    CHECK(printed.substr(rows, listed.size()) == listed);
    CHECK(printed.find("colormaps (--colormap", rows + listed.size()) != std::string::npos);
}

TEST_CASE("transfer functions: the tools' fitted table, and file errors") {
    const auto points = hso_tools::load_transfer_function("ramp");
    hso_io_transfer_table *table = nullptr;
    REQUIRE(hso_io_transfer_function("ramp", 0, 200, &table, nullptr, 0) == HSO_IO_OK);
    std::vector<std::string> notes;
    const hso_tools::TransferTable want =
        hso_tools::fit_transfer_function(points, 0, 200, "ramp", &notes);
    REQUIRE(table->desc.entry_count == want.rgba.size() / 4);
    CHECK(table->desc.window_lo == want.lo);
    CHECK(table->desc.window_hi == want.hi);
    CHECK(std::memcmp(table->desc.rgba, want.rgba.data(), want.rgba.size() * sizeof(float)) == 0);
    CHECK(table->note_count == notes.size());
    hso_io_transfer_table_free(table);

    // A far control point: fitted to the values, with the note hso-render prints.
    TempDir t;
    write_text(t.path("far.tf"), "0 0 0 0 0\n100 1 1 1 0.5\n100 1 1 1 0\n1e6 1 1 1 0\n");
    const std::string far = t.path("far.tf");
    REQUIRE(hso_io_transfer_function(far.c_str(), 0, 255, &table, nullptr, 0) == HSO_IO_OK);
    notes.clear();
    const hso_tools::TransferTable fitted = hso_tools::fit_transfer_function(
        hso_tools::load_transfer_function(far), 0, 255, far, &notes);
    CHECK(table->desc.window_hi == fitted.hi);
    CHECK(std::memcmp(table->desc.rgba, fitted.rgba.data(), fitted.rgba.size() * sizeof(float)) ==
          0);
    REQUIRE(table->note_count == notes.size());
    REQUIRE(!notes.empty());
    CHECK(std::string(table->notes[0]) == notes[0]);
    hso_io_transfer_table_free(table);
    // No range known: the plain bake over the control points.
    REQUIRE(hso_io_transfer_function(far.c_str(), NAN, NAN, &table, nullptr, 0) == HSO_IO_OK);
    CHECK(table->desc.window_hi == 1e6f);
    hso_io_transfer_table_free(table);

    write_text(t.path("bad.tf"), "0 0 0 0 0\n10 1 1 1 nope\n");
    char error[HSO_IO_ERROR_SIZE];
    table = reinterpret_cast<hso_io_transfer_table *>(1);
    CHECK(hso_io_transfer_function(t.path("bad.tf").c_str(), 0, 255, &table, error, sizeof error) ==
          HSO_IO_ERROR_INPUT);
    CHECK(table == nullptr);
    std::string want_error;
    try {
        hso_tools::load_transfer_function(t.path("bad.tf"));
    } catch (const hso_tools::ToolError &e) {
        want_error = e.what();
    }
    CHECK(!want_error.empty());
    CHECK(std::string(error) == want_error);
}

TEST_CASE("the orbit camera is hso-render's, bit for bit, with the dataset's upright orbit") {
    VolumeFile shape;
    shape.dims[0] = 256, shape.dims[1] = 256, shape.dims[2] = 113;
    shape.spacing[0] = 1, shape.spacing[1] = 1, shape.spacing[2] = 2;
    struct View {
        const char *name;
        double az, el, dist, fov;
        int ortho;
    };
    for (const View &v :
         {View{"cthead", 0, 20, 1.5, 30, 0}, View{"cthead", 123.4, -89.9, 0.7, 12, 1},
          View{"engine", -720, 90, 3, 60, 0}, View{"unknown", 10, 45, 1e4, 0.01, 1},
          View{nullptr, 0, 0, 1e-3, 179, 0}}) {
        CAPTURE(v.az);
        VolumeFile named = shape;
        named.name = v.name ? v.name : "";
        const hso_camera want = hso_tools::orbit_camera(shape, v.az, v.el, v.dist, v.fov, v.ortho != 0, 1.0f,
                                                        hso_tools::scene_orbit_base(named, "", nullptr));
        hso_camera got;
        REQUIRE(hso_io_orbit_camera(shape.dims, shape.spacing, v.name, v.az, v.el, v.dist, v.fov,
                                    v.ortho, &got, nullptr, 0) == HSO_IO_OK);
        CHECK(std::memcmp(&got, &want, sizeof got) == 0);
    }
    // cthead is stored head-down, its face towards -y: seen from -y (raised by the elevation
    // towards the top of the head, -z), the image's up mostly -z; the engine from +x, up +z.
    hso_camera a, b;
    REQUIRE(hso_io_orbit_camera(shape.dims, shape.spacing, "cthead", 0, 20, 1.5, 30, 0, &a, nullptr,
                                0) == HSO_IO_OK);
    REQUIRE(hso_io_orbit_camera(shape.dims, shape.spacing, "engine", 0, 20, 1.5, 30, 0, &b, nullptr,
                                0) == HSO_IO_OK);
    CHECK(a.position[1] < a.target[1]);
    CHECK(a.position[2] < a.target[2]);
    CHECK(a.up[2] < -0.9f);
    CHECK(b.position[0] > b.target[0]);
    CHECK(b.up[2] > 0.9f);
    // hso-render's option ranges.
    char error[HSO_IO_ERROR_SIZE];
    CHECK(hso_io_orbit_camera(shape.dims, shape.spacing, nullptr, 0, 20, 0, 30, 0, &a, error,
                              sizeof error) == HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("distance") != std::string::npos);
    CHECK(a.fov_y_degrees == 0);  // zeroed
    CHECK(hso_io_orbit_camera(shape.dims, shape.spacing, nullptr, 0, 20, 1.5, 180, 0, &a, nullptr,
                              0) == HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(hso_io_orbit_camera(shape.dims, shape.spacing, nullptr, NAN, 20, 1.5, 30, 0, &a, nullptr,
                              0) == HSO_IO_ERROR_INVALID_ARGUMENT);
    const uint32_t flat[3] = {4, 0, 4};
    CHECK(hso_io_orbit_camera(flat, shape.spacing, nullptr, 0, 20, 1.5, 30, 0, &a, nullptr, 0) ==
          HSO_IO_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("the view camera is hso-render's --view and --up about the volume's world centre") {
    VolumeFile shape;
    shape.dims[0] = 20, shape.dims[1] = 10, shape.dims[2] = 5;
    shape.spacing[0] = 1, shape.spacing[1] = 2, shape.spacing[2] = 3;
    // The identity and no view: the orbit camera, bit for bit. A placement given (as an oriented
    // file gives one) is shown as it says: no dataset's upright orbit then, as in hso-render.
    const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
    hso_camera a, b;
    REQUIRE(hso_io_orbit_camera(shape.dims, shape.spacing, "ball", 10, 20, 1.5, 30, 0, &a, nullptr, 0) == HSO_IO_OK);
    REQUIRE(hso_io_view_camera(shape.dims, shape.spacing, identity, zero, "ball", nullptr, nullptr, 10, 20, 1.5,
                               30, 0, &b, nullptr, 0) == HSO_IO_OK);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
    REQUIRE(hso_io_view_camera(shape.dims, shape.spacing, identity, zero, "cthead", nullptr, nullptr, 10, 20, 1.5,
                               30, 0, &b, nullptr, 0) == HSO_IO_OK);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
    REQUIRE(hso_io_view_camera(shape.dims, shape.spacing, nullptr, nullptr, "cthead", nullptr, nullptr, 10, 20, 1.5,
                               30, 0, &b, nullptr, 0) == HSO_IO_OK);
    CHECK(std::memcmp(&a, &b, sizeof a) != 0);
    // x flipped about a far origin: the target is the box centre in the world, the eye of the
    // anterior view straight in front of it (LPS -y), heads up.
    const float flipped[9] = {-1, 0, 0, 0, 1, 0, 0, 0, 1}, origin[3] = {100, -50, 7};
    REQUIRE(hso_io_view_camera(shape.dims, shape.spacing, flipped, origin, nullptr, "anterior", nullptr, 0, 0, 2, 30,
                               1, &a, nullptr, 0) == HSO_IO_OK);
    const double centre[3] = {100.0 - 9.5, -50.0 + 9.0, 7.0 + 6.0};
    const double diagonal = std::sqrt(20.0 * 20.0 + 20.0 * 20.0 + 15.0 * 15.0);
    for (int i = 0; i < 3; ++i) CHECK(a.target[i] == doctest::Approx(centre[i]).epsilon(1e-6));
    CHECK(a.position[0] == doctest::Approx(centre[0]).epsilon(1e-6));
    CHECK(a.position[1] == doctest::Approx(centre[1] - 2.0 * diagonal).epsilon(1e-6));
    CHECK(a.position[2] == doctest::Approx(centre[2]).epsilon(1e-6));
    CHECK((a.up[0] == 0.0f && a.up[1] == 0.0f && a.up[2] == 1.0f));
    CHECK(a.projection == HSO_PROJECTION_ORTHOGRAPHIC);
    // --up, and cthead's upright orbit only without a view.
    const float up[3] = {1, 0, 0};
    REQUIRE(hso_io_view_camera(shape.dims, shape.spacing, nullptr, nullptr, "cthead", "anterior", up, 0, 0, 2, 30, 0,
                               &b, nullptr, 0) == HSO_IO_OK);
    CHECK((b.up[0] == 1.0f && b.up[1] == 0.0f && b.up[2] == 0.0f));
    char error[HSO_IO_ERROR_SIZE];
    CHECK(hso_io_view_camera(shape.dims, shape.spacing, nullptr, nullptr, nullptr, "front", nullptr, 0, 0, 2, 30, 0,
                             &b, error, sizeof error) == HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("is not one of anterior") != std::string::npos);
    const float along[3] = {0, 1, 0};
    CHECK(hso_io_view_camera(shape.dims, shape.spacing, nullptr, nullptr, nullptr, "anterior", along, 0, 0, 2, 30, 0,
                             &b, error, sizeof error) == HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("along the view direction") != std::string::npos);
    const float nan_direction[9] = {NAN, 0, 0, 0, 1, 0, 0, 0, 1};
    CHECK(hso_io_view_camera(shape.dims, shape.spacing, nan_direction, nullptr, nullptr, nullptr, nullptr, 0, 0, 2,
                             30, 0, &b, nullptr, 0) == HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(b.fov_y_degrees == 0);  // zeroed
}

// hso-render's settings for a plain run: hso_render.cpp's defaults.
static hso_render_desc hso_render_defaults() {
    hso_render_desc rd{};
    rd.step = 0.5f;
    rd.termination_opacity = 0.99f;
    rd.background[3] = 1;
    rd.shading = HSO_SHADING_NONE;
    rd.accelerator = HSO_ACCEL_OCTREE;
    rd.leap = HSO_LEAP_EXACT;
    rd.resume = HSO_RESUME_DEFAULT;
    rd.jitter = 1;
    rd.max_samples = 100000000000ull;
    return rd;
}

TEST_CASE("a render through the C layer's volume, table and camera is hso-render's PNG") {
    TempDir t;
    const std::string ball = write_ball(t, "ball.nrrd");
    char error[HSO_IO_ERROR_SIZE];
    hso_io_volume *volume = nullptr;
    REQUIRE(hso_io_read_volume(ball.c_str(), nullptr, &volume, error, sizeof error) == HSO_IO_OK);
    CHECK(std::string(hso_io_default_transfer_function(volume, 0)) == "ramp");
    CHECK(std::string(hso_io_default_transfer_function(nullptr, 1)) == "ramp");

    hso_engine_desc desc{};
    REQUIRE(hso_io_volume_describe(volume, &desc.volume) == HSO_IO_OK);
    desc.worker_count = 2;
    hso_memory_requirements req;
    REQUIRE(hso_engine_memory_requirements(&desc, &req) == HSO_OK);
    std::vector<unsigned char> block(req.size + req.alignment);
    void *aligned =
        block.data() + (req.alignment - reinterpret_cast<uintptr_t>(block.data()) % req.alignment);
    hso_engine *engine = nullptr;
    REQUIRE(hso_engine_create(&desc, aligned, req.size, &engine) == HSO_OK);
    hso_engine_info info;
    REQUIRE(hso_engine_get_info(engine, &info) == HSO_OK);

    struct Scene {
        const char *tf;
        double az, el;
        int ortho;
        const char *extra;  // hso-render options for the same scene
    };
    for (const Scene &s : {Scene{"ramp", 30, 20, 0, "--tf ramp --azimuth 30"},
                           Scene{"engine-iso", -60, 45, 1,
                                 "--tf engine-iso --azimuth -60 --elevation 45 --ortho"}}) {
        CAPTURE(s.extra);
        hso_io_transfer_table *table = nullptr;
        REQUIRE(hso_io_transfer_function(s.tf, info.value_min, info.value_max, &table, error,
                                         sizeof error) == HSO_IO_OK);
        REQUIRE(hso_engine_set_transfer_function(engine, &table->desc) == HSO_OK);
        hso_io_transfer_table_free(table);
        hso_render_desc rd = hso_render_defaults();
        REQUIRE(hso_io_orbit_camera(volume->dims, volume->spacing, volume->name, s.az, s.el, 1.5,
                                    30, s.ortho, &rd.camera, error, sizeof error) == HSO_IO_OK);
        const uint32_t w = 48, h = 40;
        std::vector<unsigned char> pixels(w * h * 4);
        const hso_image image = {pixels.data(), w, h, 0, HSO_FORMAT_RGBA8};
        REQUIRE(hso_render(engine, &rd, &image, nullptr) == HSO_OK);
        hso_tools::write_image(t.path("mine.png"), w, h, pixels.data(), false);

        int status;
        run(quoted(hso_render_path()) + " " + quoted(ball) + " --size 48x40 --quiet " + s.extra +
                " -o " + quoted(t.path("theirs.png")),
            &status);
        REQUIRE(status == 0);
        const Bytes mine = read_bytes(t.path("mine.png")),
                    theirs = read_bytes(t.path("theirs.png"));
        CHECK(!mine.empty());
        CHECK(mine == theirs);
        size_t drawn = 0;
        for (size_t i = 3; i < pixels.size(); i += 4) drawn += pixels[i - 3] != 0;
        CHECK(drawn > 0);  // the ball is in view
        std::remove(t.path("theirs.png").c_str());
    }
    hso_engine_destroy(engine);
    hso_io_volume_free(volume);
}

TEST_CASE("hso_io_read_volume_info: hso_io_read_volume's fields without the voxels") {
    TempDir t;
    const std::string ball = write_ball(t, "ball.nrrd");
    char error[HSO_IO_ERROR_SIZE];
    hso_io_volume *whole = nullptr, *info = nullptr;
    REQUIRE(hso_io_read_volume(ball.c_str(), nullptr, &whole, error, sizeof error) == HSO_IO_OK);
    REQUIRE_MESSAGE(hso_io_read_volume_info(ball.c_str(), nullptr, &info, error, sizeof error) == HSO_IO_OK, error);
    CHECK(info->voxels == nullptr);
    CHECK(info->size_bytes == 0);
    CHECK(std::string(info->name) == whole->name);
    CHECK(std::string(info->format) == whole->format);
    CHECK(info->type == whole->type);
    CHECK(std::memcmp(info->dims, whole->dims, sizeof info->dims) == 0);
    CHECK(std::memcmp(info->spacing, whole->spacing, sizeof info->spacing) == 0);
    CHECK(std::memcmp(info->direction, whole->direction, sizeof info->direction) == 0);
    CHECK(info->note_count == whole->note_count);
    hso_io_volume_free(info);
    hso_io_volume_free(whole);
    // Slice stacks and DICOM cannot be read a box at a time: said so.
    hso_io_volume *none = reinterpret_cast<hso_io_volume *>(1);
    CHECK(hso_io_read_volume_info(t.path("").c_str(), nullptr, &none, error, sizeof error) == HSO_IO_ERROR_INPUT);
    CHECK(none == nullptr);
    CHECK(std::string(error).find("box reads are not supported") != std::string::npos);
}

TEST_CASE("hso_io_render_bricks is hso-render --bricks / --max-memory, PNG for PNG") {
    TempDir t;
    const std::string ball = write_ball(t, "ball.nrrd");
    char error[HSO_IO_ERROR_SIZE];
    hso_io_volume *info = nullptr;
    REQUIRE(hso_io_read_volume_info(ball.c_str(), nullptr, &info, error, sizeof error) == HSO_IO_OK);
    struct Case {
        uint32_t bricks;
        int by_work;
        const char *extra;  // hso-render options for the same request
    };
    for (const Case &c : {Case{3, 0, "--bricks 3 --tf ramp --azimuth 30"}, Case{4, 1, "--bricks 4 --cut work --tf ramp --azimuth 30"}}) {
        CAPTURE(c.extra);
        hso_render_desc rd = hso_render_defaults();
        rd.termination_opacity = 1.0f;  // hso-render's brick default
        REQUIRE(hso_io_orbit_camera(info->dims, info->spacing, info->name, 30, 20, 1.5, 30, 0, &rd.camera, error,
                                    sizeof error) == HSO_IO_OK);
        const uint32_t w = 48, h = 40;
        std::vector<unsigned char> pixels(w * h * 4);
        const hso_image image = {pixels.data(), w, h, 0, HSO_FORMAT_RGBA8};
        hso_io_brick_options options{};
        options.bricks = c.bricks;
        options.cut_by_work = c.by_work;
        struct Seen {
            uint32_t calls = 0, last = 0, total = 0;
        } seen;
        options.progress = [](uint32_t done, uint32_t total, void *user) {
            Seen *s = static_cast<Seen *>(user);
            ++s->calls;
            s->last = done;
            s->total = total;
        };
        options.user = &seen;
        hso_io_brick_report report;
        REQUIRE_MESSAGE(hso_io_render_bricks(ball.c_str(), nullptr, "ramp", &rd, &options, &image, &report, error,
                                             sizeof error) == HSO_IO_OK,
                        error);
        CHECK(report.brick_count == c.bricks);
        CHECK(seen.calls == c.bricks + 1);
        CHECK(seen.last == c.bricks);
        CHECK(seen.total == c.bricks);
        CHECK(report.least_brick_samples <= report.most_brick_samples);
        CHECK(report.work_balance == doctest::Approx(double(report.least_brick_samples) / double(report.most_brick_samples)));
        CHECK(report.samples > 0);
        CHECK(report.decoded_copy_bytes == 0);  // a stored NRRD is read in place
        CHECK(report.peak_resident_bytes > 0);
        hso_tools::write_image(t.path("mine.png"), w, h, pixels.data(), false);
        int status;
        run(quoted(hso_render_path()) + " " + quoted(ball) + " --size 48x40 --quiet " + c.extra + " -o " +
                quoted(t.path("theirs.png")),
            &status);
        REQUIRE(status == 0);
        CHECK(read_bytes(t.path("mine.png")) == read_bytes(t.path("theirs.png")));
        std::remove(t.path("theirs.png").c_str());
    }
    // A zero camera is hso-render's default orbit; RGBA32F with a padded row.
    {
        hso_render_desc rd = hso_render_defaults();
        rd.termination_opacity = 1.0f;
        const uint32_t w = 32, h = 24, stride = 32 * 16 + 64;
        std::vector<unsigned char> pixels(stride * h, 0xAB);
        const hso_image image = {pixels.data(), w, h, stride, HSO_FORMAT_RGBA32F};
        hso_io_brick_options options{};
        options.max_memory = uint64_t(1) << 32;
        REQUIRE(hso_io_render_bricks(ball.c_str(), nullptr, nullptr, &rd, &options, &image, nullptr, error,
                                     sizeof error) == HSO_IO_OK);
        for (uint32_t y = 0; y < h; ++y)  // the padding is not the image's
            for (uint32_t i = w * 16; i < stride; ++i) CHECK(pixels[y * stride + i] == 0xAB);
        float corner[4];
        std::memcpy(corner, pixels.data(), sizeof corner);
        CHECK(corner[3] == 1.0f);  // the default background, opaque black
    }
    // Refusals: a status and a message, the image untouched.
    std::vector<unsigned char> pixels(16 * 16 * 4, 7);
    const hso_image image = {pixels.data(), 16, 16, 0, HSO_FORMAT_RGBA8};
    hso_render_desc rd = hso_render_defaults();
    hso_io_brick_options options{};
    CHECK(hso_io_render_bricks(ball.c_str(), nullptr, nullptr, &rd, &options, &image, nullptr, error, sizeof error) ==
          HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("max_memory") != std::string::npos);
    options.bricks = 2;
    rd.mode = HSO_MODE_MIP;
    CHECK(hso_io_render_bricks(ball.c_str(), nullptr, nullptr, &rd, &options, &image, nullptr, error, sizeof error) ==
          HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("projection") != std::string::npos);
    rd.mode = HSO_MODE_COMPOSITE;
    options.max_memory = 1 << 20;
    CHECK(hso_io_render_bricks(ball.c_str(), nullptr, nullptr, &rd, &options, &image, nullptr, error, sizeof error) ==
          HSO_IO_ERROR_INVALID_ARGUMENT);
    CHECK(std::string(error).find("leaves nothing for the voxels") != std::string::npos);
    options.max_memory = 0;
    CHECK(hso_io_render_bricks(t.path("missing.nrrd").c_str(), nullptr, nullptr, &rd, &options, &image, nullptr, error,
                               sizeof error) == HSO_IO_ERROR_INPUT);
    CHECK(hso_io_render_bricks(nullptr, nullptr, nullptr, &rd, &options, &image, nullptr, error, sizeof error) ==
          HSO_IO_ERROR_NULL_POINTER);
    for (unsigned char p : pixels) CHECK(p == 7);
    hso_io_volume_free(info);
}
