// hso-render's --view through the readers' orientation: a marker on the patient's anterior,
// left, superior side shows where radiologists expect it in each of the six views (facing the
// patient, the patient's left is on the image's right; from below, anterior up and the
// patient's left on the right: the radiological axial view), whether the file stores the voxels
// in LPS order (NRRD) or in NIfTI's common radiological RAS-flipped order; --up turns the image.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/core/engine_session.h"
#include "common/zlib/volume_file.h"
#include "common/zlib/volume_formats.h"
#include "formats/format_fixtures.h"

using namespace hso_test;
using hso_tools::VolumeFile;

namespace {

constexpr int kN = 24;
constexpr uint32_t kImage = 48;

// A faint head (a sphere) with a bright marker at patient left, anterior, superior (LPS index
// (17, 6, 17) when stored in LPS order).
uint8_t head(int x, int y, int z) {
    const double dx = x - 11.5, dy = y - 11.5, dz = z - 11.5;
    const double mx = x - 17.0, my = y - 6.0, mz = z - 17.0;
    if (mx * mx + my * my + mz * mz < 9.0) return 250;
    return dx * dx + dy * dy + dz * dz < 100.0 ? 40 : 0;
}

// Stored in LPS index order, a NRRD saying so.
Bytes lps_nrrd() {
    Bytes b = text_bytes("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 24 24 24\nspace: left-posterior-superior\n"
                         "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (-11.5,-11.5,-11.5)\n"
                         "encoding: raw\n\n");
    for (int z = 0; z < kN; ++z)
        for (int y = 0; y < kN; ++y)
            for (int x = 0; x < kN; ++x) b.push_back(head(x, y, z));
    return b;
}

// The same head stored as NIfTI files often are: index i runs from the patient's left to their
// right (i = 23 - x) and j from posterior to anterior (j = 23 - y), which in NIfTI's RAS world
// is an identity sform; voxel (0, 0, 0) is the LPS file's voxel (23, 23, 0), at LPS (11.5, 11.5,
// -11.5), RAS (-11.5, -11.5, -11.5).
Bytes ras_nifti() {
    NiftiFields f;
    f.dims[0] = f.dims[1] = f.dims[2] = kN;
    f.sform_code = 1;
    f.srow[0][3] = -11.5f;
    f.srow[1][3] = -11.5f;
    f.srow[2][3] = -11.5f;
    Bytes b = nifti_header(f);
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) b.push_back(head(kN - 1 - i, kN - 1 - j, k));
    return b;
}

// Where the marker lands in the image: the centroid of the bright pixels, in [-1, 1] (x right,
// y up).
struct Spot {
    double x, y;
    int pixels;
};
Spot marker_spot(const VolumeFile &v, const std::string &view, const double *up = nullptr) {
    hso_tools::EngineSession session(v, 1, 0, false);
    // Only the marker's values are visible.
    const float rgba[8] = {1, 1, 1, 0, 1, 1, 1, 1};
    hso_transfer_function_desc tf{};
    tf.rgba = rgba;
    tf.entry_count = 2;
    tf.window_lo = 200;
    tf.window_hi = 201;
    REQUIRE(hso_engine_set_transfer_function(session.get(), &tf) == HSO_OK);
    hso_render_desc rd{};
    rd.camera = hso_tools::orbit_camera(v, 0.0, 0.0, 2.0, 30.0, true, 1.0f, hso_tools::orbit_base(view, up));
    std::vector<float> px(size_t(kImage) * kImage * 4);
    hso_image image{};
    image.pixels = px.data();
    image.width = image.height = kImage;
    image.format = HSO_FORMAT_RGBA32F;
    REQUIRE(hso_render(session.get(), &rd, &image, nullptr) == HSO_OK);
    Spot s{0, 0, 0};
    for (uint32_t y = 0; y < kImage; ++y)
        for (uint32_t x = 0; x < kImage; ++x)
            if (px[4 * (y * kImage + x) + 3] > 0.5f) {
                s.x += (x + 0.5) / kImage * 2.0 - 1.0;
                s.y += 1.0 - (y + 0.5) / kImage * 2.0;
                ++s.pixels;
            }
    if (s.pixels) {
        s.x /= s.pixels;
        s.y /= s.pixels;
    }
    return s;
}

}  // namespace

TEST_CASE("anatomical views show the patient's sides where radiologists expect, from either storage order") {
    TempDir t;
    write_file(t.path("head.nrrd"), lps_nrrd());
    write_file(t.path("head.nii"), ras_nifti());
    const VolumeFile lps = hso_tools::load_volume(t.path("head.nrrd"), {});
    const VolumeFile ras = hso_tools::load_volume(t.path("head.nii"), {});
    CHECK(axis_codes(lps.orientation) == "LPS");
    CHECK(axis_codes(ras.orientation) == "RAS");
    // The marker is left (+x), anterior (-y), superior (+z). Expected image side per view
    // (+1 right / up, -1 left / down).
    struct Expect {
        const char *view;
        int x, y;
    };
    const Expect expect[] = {
        {"anterior", +1, +1},   // facing the patient: their left on the image right
        {"posterior", -1, +1},  // from behind: their left on the left
        {"left", -1, +1},       // from the left side: the face (anterior) to the image left
        {"right", +1, +1},      // from the right side: the face to the right
        {"superior", -1, +1},   // from above, anterior up: their left on the left
        {"inferior", +1, +1},   // from below, anterior up: their left on the right (radiological)
    };
    for (const VolumeFile *v : {&lps, &ras}) {
        CAPTURE(v->format);
        for (const Expect &e : expect) {
            CAPTURE(std::string(e.view));
            const Spot s = marker_spot(*v, e.view);
            REQUIRE(s.pixels > 10);
            CHECK(s.x * e.x > 0.15);
            CHECK(s.y * e.y > 0.15);
        }
    }
    // The two files put the marker on the same pixels.
    for (const Expect &e : expect) {
        const Spot a = marker_spot(lps, e.view), b = marker_spot(ras, e.view);
        CHECK(a.pixels == b.pixels);
        CHECK(std::fabs(a.x - b.x) < 1e-9);
        CHECK(std::fabs(a.y - b.y) < 1e-9);
    }
    // --up: the anterior view with the patient's left up puts the marker at the top, and
    // superior on the image left (image right = forward x up = (0,1,0) x (1,0,0) = -z).
    const double left_up[3] = {1, 0, 0};
    const Spot s = marker_spot(lps, "anterior", left_up);
    CHECK(s.y > 0.15);
    CHECK(s.x < -0.15);
}
