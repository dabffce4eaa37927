#include "engine_session.h"

#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include "tool_error.h"

namespace hso_tools {

void check(hso_status s, const std::string &what) {
    if (s != HSO_OK) throw ToolError(what + ": " + hso_status_string(s));
}

EngineSession::EngineSession(const VolumeFile &volume, uint32_t workers, uint32_t levels,
                             bool distance_map, hso_simd simd) {
    hso_engine_desc desc{};
    desc.volume.voxels = volume.voxels();
    desc.volume.type = volume.type;
    for (int a = 0; a < 3; ++a) {
        desc.volume.dims[a] = volume.dims[a];
        desc.volume.spacing[a] = volume.spacing[a];
    }
    desc.worker_count = workers;
    desc.octree_levels = levels;
    desc.build_distance_map = distance_map ? 1 : 0;
    desc.simd = simd;
    check(hso_engine_memory_requirements(&desc, &requirements_), "engine memory query");
    const size_t size = (requirements_.size + requirements_.alignment - 1) & ~(requirements_.alignment - 1);
    memory_ = std::aligned_alloc(requirements_.alignment, size);
    if (!memory_) throw ToolError("cannot allocate " + std::to_string(size) + " bytes for the engine");
    const hso_status s = hso_engine_create(&desc, memory_, requirements_.size, &engine_);
    if (s != HSO_OK) {
        std::free(memory_);
        memory_ = nullptr;
        check(s, "engine creation");
    }
}

EngineSession::~EngineSession() {
    hso_engine_destroy(engine_);
    std::free(memory_);
}

hso_engine_info EngineSession::info() const {
    hso_engine_info i{};
    check(hso_engine_get_info(engine_, &i), "engine info");
    return i;
}

const char *simd_name(hso_simd level) {
    switch (level) {
        case HSO_SIMD_SCALAR: return "scalar";
        case HSO_SIMD_AVX2: return "avx2";
        case HSO_SIMD_AVX512: return "avx512";
        default: return "auto";
    }
}

hso_simd parse_simd(const std::string &option, const std::string &value) {
    for (hso_simd s : {HSO_SIMD_AUTO, HSO_SIMD_SCALAR, HSO_SIMD_AVX2, HSO_SIMD_AVX512})
        if (value == simd_name(s)) return s;
    throw UsageError(option + ": '" + value + "' is not one of auto|scalar|avx2|avx512");
}

hso_camera orbit_camera(const VolumeFile &v, double azimuth_deg, double elevation_deg,
                        double distance, double fov_deg, bool orthographic, float up_sign) {
    const double pi = 3.14159265358979323846;
    const double az = azimuth_deg * pi / 180.0, el = elevation_deg * pi / 180.0;
    double centre[3], diag2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double lo = -0.5 * v.spacing[a], hi = (v.dims[a] - 0.5) * v.spacing[a];
        centre[a] = 0.5 * (lo + hi);
        diag2 += (hi - lo) * (hi - lo);
    }
    const double diag = std::sqrt(diag2);
    // Direction from the centre to the eye, and "up" as the derivative of that direction with
    // respect to elevation: always perpendicular to the view, continuous through the poles.
    const double dir[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    const double up[3] = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
    hso_camera c{};
    c.projection = orthographic ? HSO_PROJECTION_ORTHOGRAPHIC : HSO_PROJECTION_PERSPECTIVE;
    for (int a = 0; a < 3; ++a) {
        c.position[a] = float(centre[a] + distance * diag * dir[a]);
        c.target[a] = float(centre[a]);
        c.up[a] = float(up_sign * up[a]);
    }
    c.fov_y_degrees = float(fov_deg);
    c.view_height = orthographic ? float(diag) : 0.0f;
    return c;
}

}  // namespace hso_tools
