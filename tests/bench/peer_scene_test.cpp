// hso-bench's VTK peer is handed hso-render's scene: the camera parameters vtk_peer.py receives
// are hso's orbit camera (recomputed here from the orbit's definition, not from the code under
// test), with cthead's up flipped, and the scene JSON carries the volume, spacing, opacity unit
// distance and control points unchanged. No VTK needed: this checks what the driver is told.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "hso_bench/peer_scene.h"
#include "hso_bench/scene.h"

namespace {

hso_tools::VolumeFile volume(const char *name, uint32_t x, uint32_t y, uint32_t z, float sx, float sy, float sz) {
    hso_tools::VolumeFile v;
    v.path = std::string("/data/") + name + ".raw.gz";
    v.name = name;
    v.dims[0] = x, v.dims[1] = y, v.dims[2] = z;
    v.spacing[0] = sx, v.spacing[1] = sy, v.spacing[2] = sz;
    return v;
}

// The orbit from its definition: 30 degrees azimuth about z, 20 elevation, 1.5 diagonals of the
// box [-0.5, dims - 0.5] * spacing from its centre, up = d(direction)/d(elevation) * up_sign.
void expect_orbit(const hso_bench::VtkCamera &c, const hso_tools::VolumeFile &v, double up_sign) {
    const double pi = 3.14159265358979323846, az = 30 * pi / 180, el = 20 * pi / 180;
    const double dir[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    const double up[3] = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
    double centre[3], d2 = 0;
    for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * (double(v.dims[a]) - 1.0) * v.spacing[a];
        d2 += double(v.dims[a]) * v.spacing[a] * double(v.dims[a]) * v.spacing[a];
    }
    const double diag = std::sqrt(d2);
    for (int a = 0; a < 3; ++a) {
        CHECK(c.focal_point[a] == doctest::Approx(centre[a]).epsilon(1e-6));
        CHECK(c.position[a] == doctest::Approx(centre[a] + 1.5 * diag * dir[a]).epsilon(1e-5));
        CHECK(c.view_up[a] == doctest::Approx(up_sign * up[a]).epsilon(1e-6));
    }
    CHECK(c.view_angle == 30.0);
    CHECK(c.parallel_scale == doctest::Approx(0.5 * diag).epsilon(1e-6));
}

}  // namespace

TEST_CASE("the VTK camera is hso-render's orbit, cthead's up flipped") {
    const hso_tools::VolumeFile engine = volume("engine", 256, 256, 128, 1, 1, 1);
    const hso_tools::VolumeFile cthead = volume("cthead", 256, 256, 113, 1, 1, 2);
    const hso_tools::VolumeFile lobster = volume("lobster", 301, 324, 56, 1, 1, 1.4f);
    for (bool parallel : {false, true}) {
        const hso_bench::VtkCamera e = hso_bench::vtk_camera(hso_bench::scene_desc(engine, parallel, false, 1).camera, engine);
        expect_orbit(e, engine, 1);
        CHECK(e.parallel == parallel);
        expect_orbit(hso_bench::vtk_camera(hso_bench::scene_desc(cthead, parallel, true, 1).camera, cthead), cthead, -1);
        expect_orbit(hso_bench::vtk_camera(hso_bench::scene_desc(lobster, parallel, false, 1).camera, lobster), lobster, 1);
    }
    // The view up VTK is given is already perpendicular to the view (VTK would re-orthogonalise it).
    const hso_bench::VtkCamera c = hso_bench::vtk_camera(hso_bench::scene_desc(cthead, false, false, 1).camera, cthead);
    double dot = 0;
    for (int a = 0; a < 3; ++a) dot += (c.focal_point[a] - c.position[a]) * c.view_up[a];
    CHECK(std::fabs(dot) < 1e-3);
}

TEST_CASE("the scene JSON carries spacing, unit distance, control points and steps unchanged") {
    const hso_tools::VolumeFile cthead = volume("cthead", 256, 256, 113, 1, 1, 2);
    const hso_tools::VolumeFile lobster = volume("lobster", 301, 324, 56, 1, 1, 1.4f);
    CHECK(hso_bench::opacity_unit_distance(cthead) == 1.0);
    CHECK(hso_bench::opacity_unit_distance(volume("v", 4, 4, 4, 2, 0.5f, 3)) == 0.5);
    std::vector<hso_tools::ControlPoint> points(2);
    points[0] = {0, {0, 0, 0, 0}};
    points[1] = {1450, {0.25f, 0.5f, 0.75f, 1}};
    hso_bench::PeerScene s;
    s.mapper = "fixed-point";
    s.steps = {2, 0.5};
    s.shade = true;
    const std::string j =
        hso_bench::peer_scene_json(lobster, points, hso_bench::scene_desc(lobster, false, true, 1).camera, s);
    CHECK(j.find("\"path\": \"/data/lobster.raw.gz\"") != std::string::npos);
    CHECK(j.find("\"dims\": [301, 324, 56]") != std::string::npos);
    CHECK(j.find("\"type\": \"uint8\"") != std::string::npos);
    CHECK(j.find("\"spacing\": [1, 1, 1.3999999761581421]") != std::string::npos);
    CHECK(j.find("\"opacity_unit_distance\": 1,") != std::string::npos);
    CHECK(j.find("\"control_points\": [[0, 0, 0, 0, 0], [1450, 0.25, 0.5, 0.75, 1]]") != std::string::npos);
    CHECK(j.find("\"enabled\": true, \"ambient\": 0.25, \"diffuse\": 0.75, \"specular\": 0.29999999999999999, "
                 "\"specular_power\": 32") != std::string::npos);
    CHECK(j.find("\"parallel\": false") != std::string::npos);
    CHECK(j.find("\"steps\": [2, 0.5]") != std::string::npos);
    CHECK(j.find("\"mapper\": \"fixed-point\"") != std::string::npos);
}
