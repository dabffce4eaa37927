// hso-bench's VolPack peer sees hso's scene: hso-volpack-peer (HSO_VOLPACK_PEER, set by CTest)
// renders a small anisotropic volume of two overlapping balls, a dense red one in front of a
// translucent blue one, through hso-bench's own scene writer and reader, and its image is
// compared with hso's converged image of the same orthographic view. The bound on their RMSE
// is what VolPack's one sample per slice and 8-bit opacities cost on this volume; the same
// comparison against hso's image half a pixel to the side (either axis), or seen from behind
// (mirrored back, so every pixel is the same ray composited the other way), must exceed it,
// so the test fails if the driver's half-pixel offset or depth sign were wrong.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "common/core/engine_session.h"
#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "hso_bench/peer_process.h"
#include "hso_bench/scene.h"
#include "hso_bench/volpack_driver.h"

namespace {

constexpr uint32_t kSize = 96;
// Measured: RMSE 0.0029 against hso's image; 0.0077 against hso's half a pixel to the side
// (either axis), 0.0101 seen from behind. The driver with its half-pixel offset left out gave
// 0.0102 (0.0077 with it left out along x alone, 0.0074 along y alone), with the other depth
// sign 0.0083. The bound sits between, with room on both sides.
constexpr double kBound = 0.0045;

// 40 x 36 x 28 voxels of spacing (1, 1, 1.5): two Gaussian blobs (sigma 3 world units), their
// centres 6 units either side of the volume's centre along the view direction of the scene's
// orbit camera, the nearer one peaking at 250, the farther at 140. Smooth, so that VolPack's one
// sample per slice costs little, and sharp enough at pixel scale that half a pixel shows.
hso_tools::VolumeFile two_blobs(const std::string &path) {
    hso_tools::VolumeFile v;
    v.path = path;
    v.name = "blobs";
    v.dims[0] = 40, v.dims[1] = 36, v.dims[2] = 28;
    v.spacing[0] = 1, v.spacing[1] = 1, v.spacing[2] = 1.5f;
    const double pi = 3.14159265358979323846, az = hso_bench::kAzimuth * pi / 180, el = hso_bench::kElevation * pi / 180;
    const double towards_eye[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    const double separation = 6.0, sigma = 3.0;
    double centre[3];
    for (int a = 0; a < 3; ++a) centre[a] = 0.5 * (v.dims[a] - 1) * v.spacing[a];
    std::vector<uint8_t> voxels(size_t(v.voxel_count()));
    for (uint32_t k = 0; k < v.dims[2]; ++k)
        for (uint32_t j = 0; j < v.dims[1]; ++j)
            for (uint32_t i = 0; i < v.dims[0]; ++i) {
                const double p[3] = {i * v.spacing[0], j * v.spacing[1], k * v.spacing[2]};
                double value = 0;
                for (double side : {1.0, -1.0}) {
                    double d2 = 0;
                    for (int a = 0; a < 3; ++a) {
                        const double d = p[a] - centre[a] - side * separation * towards_eye[a];
                        d2 += d * d;
                    }
                    value += (side > 0 ? 250.0 : 140.0) * std::exp(-d2 / (2 * sigma * sigma));
                }
                voxels[(size_t(k) * v.dims[1] + j) * v.dims[0] + i] = uint8_t(std::lround(std::fmin(value, 255.0)));
            }
    v.storage.resize((voxels.size() + 1) / 2);
    std::memcpy(v.storage.data(), voxels.data(), voxels.size());
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char *>(voxels.data()), std::streamsize(voxels.size()));
    REQUIRE(f.good());
    return v;
}

std::vector<float> render_hso(hso_engine *engine, const hso_camera &camera, double step) {
    hso_render_desc rd{};
    rd.camera = camera;
    rd.step = float(step);
    std::vector<float> px(size_t(kSize) * kSize * 4);
    hso_image image{};
    image.pixels = px.data();
    image.width = image.height = kSize;
    image.format = HSO_FORMAT_RGBA32F;
    REQUIRE(hso_render(engine, &rd, &image, nullptr) == HSO_OK);
    return px;
}

double rmse(const std::vector<float> &a, const std::vector<float> &b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    return std::sqrt(s / double(a.size()));
}

}  // namespace

TEST_CASE("hso-volpack-peer renders hso's scene: same place, same depth order, a small error") {
    const char *driver = std::getenv("HSO_VOLPACK_PEER");
    REQUIRE_MESSAGE(driver, "HSO_VOLPACK_PEER (the driver's path) is not set");
    REQUIRE(hso_bench::volpack_unavailable_reason(driver).empty());
    hso_bench::TempDir dir;
    const hso_tools::VolumeFile v = two_blobs(dir.path + "/blobs_40x36x28_uint8.raw");
    const hso_tools::TransferTable tf = hso_tools::bake_transfer_function(hso_tools::parse_transfer_function(
        "0 0 0 1 0\n255 1 0.1 0 0.8\n",
        "test"));
    hso_tools::EngineSession session(v, 1, 0, false);
    const hso_transfer_function_desc tfd = tf.desc();
    REQUIRE(hso_engine_set_transfer_function(session.get(), &tfd) == HSO_OK);
    const hso_camera camera = hso_bench::scene_desc(v, true, false, 1.0).camera;

    hso_bench::VolpackSettings s;
    s.size = kSize;
    s.warmup = 0;
    s.frames = 2;
    s.classifications = 2;
    const hso_bench::VolpackRun run =
        hso_bench::run_volpack_peer(driver, hso_bench::volpack_scene_text(v, tf, camera, s), kSize, 60);
    CHECK(run.version == "1.1");
    CHECK(run.classify_ms.size() == 2);
    CHECK(run.render_ms.size() == 2);
    CHECK((run.principal_axis == "x" || run.principal_axis == "y" || run.principal_axis == "z"));
    // The view runs along (cos 20 cos 30, cos 20 sin 30, sin 20); z's spacing is 1.5.
    const double f[3] = {0.8137976813493738, 0.4698463103929542, 0.3420201433256687};
    CHECK(run.opacity_exponent == doctest::Approx(1.0 / std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2] / 2.25)));

    const std::vector<float> reference = render_hso(session.get(), camera, 0.125);
    const double error = rmse(run.image, reference);
    MESSAGE("RMSE against hso: " << error);
    CHECK(error < kBound);

    // Half a pixel to the side: pan_camera moves the camera by image heights.
    for (int axis = 0; axis < 2; ++axis) {
        hso_camera shifted = camera;
        hso_tools::pan_camera(&shifted, v, axis == 0 ? 0.5 / kSize : 0.0, axis == 1 ? 0.5 / kSize : 0.0);
        const double e = rmse(run.image, render_hso(session.get(), shifted, 0.125));
        MESSAGE("RMSE against hso half a pixel along " << (axis ? "y" : "x") << ": " << e);
        CHECK(e > kBound);
    }
    // From behind: the eye mirrored through the target turns right into left, so pixel x of that
    // image is pixel size - 1 - x of this one, composited from the other end.
    hso_camera behind = camera;
    for (int a = 0; a < 3; ++a) behind.position[a] = 2 * camera.target[a] - camera.position[a];
    const std::vector<float> back = render_hso(session.get(), behind, 0.125);
    std::vector<float> mirrored(back.size());
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x)
            for (int c = 0; c < 4; ++c)
                mirrored[(size_t(y) * kSize + x) * 4 + c] = back[(size_t(y) * kSize + (kSize - 1 - x)) * 4 + c];
    const double e_back = rmse(run.image, mirrored);
    MESSAGE("RMSE against hso seen from behind: " << e_back);
    CHECK(e_back > kBound);
}
