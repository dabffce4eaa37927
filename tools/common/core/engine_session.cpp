#include "common/core/engine_session.h"

#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include "common/core/tool_error.h"

namespace hso_tools {

void check(hso_status s, const std::string &what) {
    if (s != HSO_OK) throw ToolError(what + ": " + hso_status_string(s));
}

namespace {

hso_engine_desc engine_desc(const VolumeFile &volume, uint32_t workers, uint32_t levels, bool distance_map,
                            hso_simd simd, bool preintegration, const VoxelBox *owned) {
    hso_engine_desc desc{};
    desc.volume.voxels = volume.voxels();
    desc.volume.type = volume.type;
    for (int a = 0; a < 3; ++a) {
        desc.volume.dims[a] = volume.dims[a];
        desc.volume.spacing[a] = volume.spacing[a];
        desc.volume.origin[a] = float(volume.orientation.origin[a]);
        for (int b = 0; b < 3; ++b) desc.volume.direction[3 * a + b] = float(volume.orientation.direction[a][b]);
        if (volume.global_dims[0]) {
            if (!owned) throw ToolError("a brick needs the box it owns");
            desc.volume.global_dims[a] = volume.global_dims[a];
            desc.volume.brick_offset[a] = volume.box_first[a];
            desc.volume.owned_first[a] = owned->first[a];
            desc.volume.owned_end[a] = owned->end[a];
        }
    }
    desc.worker_count = workers;
    desc.octree_levels = levels;
    desc.build_distance_map = distance_map ? 1 : 0;
    desc.simd = simd;
    desc.preintegration = preintegration ? 1 : 0;
    return desc;
}

}  // namespace

uint64_t engine_bytes(const VolumeFile &volume, uint32_t workers, uint32_t levels, bool distance_map, hso_simd simd,
                      const VoxelBox *owned) {
    hso_engine_desc desc = engine_desc(volume, workers, levels, distance_map, simd, false, owned);
    // The size depends on the shape only: a stand-in for voxels not read yet, aligned for any type.
    alignas(16) static const unsigned char stand_in[16] = {};
    if (!desc.volume.voxels) desc.volume.voxels = stand_in;
    hso_memory_requirements r;
    check(hso_engine_memory_requirements(&desc, &r), "engine memory query");
    return uint64_t(r.size) + r.alignment;
}

EngineSession::EngineSession(const VolumeFile &volume, uint32_t workers, uint32_t levels,
                             bool distance_map, hso_simd simd, bool preintegration, const VoxelBox *owned) {
    desc_ = engine_desc(volume, workers, levels, distance_map, simd, preintegration, owned);
    check(hso_engine_memory_requirements(&desc_, &requirements_), "engine memory query");
    const size_t size = (requirements_.size + requirements_.alignment - 1) & ~(requirements_.alignment - 1);
    memory_ = std::aligned_alloc(requirements_.alignment, size);
    if (!memory_) throw ToolError("cannot allocate " + std::to_string(size) + " bytes for the engine");
    const hso_status s = hso_engine_create(&desc_, memory_, requirements_.size, &engine_);
    if (s != HSO_OK) {
        std::free(memory_);
        memory_ = nullptr;
        check(s, "engine creation");
    }
}

void EngineSession::recreate() {
    hso_engine_destroy(engine_);
    engine_ = nullptr;
    check(hso_engine_create(&desc_, memory_, requirements_.size, &engine_), "engine creation");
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
                        double distance, double fov_deg, bool orthographic, float up_sign, const OrbitBase &base) {
    const double pi = 3.14159265358979323846;
    const double az = azimuth_deg * pi / 180.0, el = elevation_deg * pi / 180.0;
    double centre[3], diag;
    world_centre(v, centre, &diag);
    // Direction from the centre to the eye, and "up" as the derivative of that direction with
    // respect to elevation: always perpendicular to the view, continuous through the poles.
    // side = up x eye completes the base (the world y axis for the default one).
    const double *e = base.eye, *u = base.up;
    const double side[3] = {u[1] * e[2] - u[2] * e[1], u[2] * e[0] - u[0] * e[2], u[0] * e[1] - u[1] * e[0]};
    double dir[3], up[3];
    for (int a = 0; a < 3; ++a) {
        const double around = std::cos(az) * e[a] + std::sin(az) * side[a];
        dir[a] = std::cos(el) * around + std::sin(el) * u[a];
        up[a] = -std::sin(el) * around + std::cos(el) * u[a];
    }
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

OrbitBase orbit_base(const std::string &view, const double *up) {
    OrbitBase b;
    if (!view.empty() && !anatomical_view(view, b.eye, b.up))
        throw UsageError("--view: '" + view + "' is not one of anterior|posterior|left|right|superior|inferior");
    if (!up) return b;
    const double n = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    if (!(n > 0.0) || !std::isfinite(n)) throw UsageError("--up: the vector is zero");
    for (int a = 0; a < 3; ++a) b.up[a] = up[a] / n;
    // The eye direction made perpendicular to the new up.
    const double d = b.eye[0] * b.up[0] + b.eye[1] * b.up[1] + b.eye[2] * b.up[2];
    for (int a = 0; a < 3; ++a) b.eye[a] -= d * b.up[a];
    const double m = std::sqrt(b.eye[0] * b.eye[0] + b.eye[1] * b.eye[1] + b.eye[2] * b.eye[2]);
    if (!(m > 1e-6)) throw UsageError("--up: the vector points along the view direction");
    for (double &x : b.eye) x /= m;
    return b;
}

void pan_camera(hso_camera *c, const VolumeFile &v, double pan_x, double pan_y) {
    if (pan_x == 0.0 && pan_y == 0.0) return;
    double forward[3], up[3], right[3];
    for (int a = 0; a < 3; ++a) {
        forward[a] = double(c->target[a]) - double(c->position[a]);
        up[a] = c->up[a];
    }
    const double distance = std::sqrt(forward[0] * forward[0] + forward[1] * forward[1] + forward[2] * forward[2]);
    if (!(distance > 0.0)) return;  // not a camera hso_render accepts; leave it to refuse
    for (double &f : forward) f /= distance;
    // The engine's frame (camera.cpp): right = forward x up, up re-made perpendicular.
    right[0] = forward[1] * up[2] - forward[2] * up[1];
    right[1] = forward[2] * up[0] - forward[0] * up[2];
    right[2] = forward[0] * up[1] - forward[1] * up[0];
    const double rl = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    if (!(rl > 0.0)) return;
    for (double &r : right) r /= rl;
    up[0] = right[1] * forward[2] - right[2] * forward[1];
    up[1] = right[2] * forward[0] - right[0] * forward[2];
    up[2] = right[0] * forward[1] - right[1] * forward[0];
    double height = c->view_height;
    if (c->projection == HSO_PROJECTION_PERSPECTIVE) {
        const double fov = c->fov_y_degrees == 0.0f ? 30.0 : double(c->fov_y_degrees);
        height = 2.0 * distance * std::tan(0.5 * fov * 3.14159265358979323846 / 180.0);
    } else if (height == 0.0) {
        double diag2 = 0.0;
        for (int a = 0; a < 3; ++a) diag2 += double(v.dims[a]) * v.spacing[a] * double(v.dims[a]) * v.spacing[a];
        height = std::sqrt(diag2);
    }
    for (int a = 0; a < 3; ++a) {
        const double shift = height * (pan_x * right[a] + pan_y * up[a]);
        c->position[a] = float(double(c->position[a]) + shift);
        c->target[a] = float(double(c->target[a]) + shift);
    }
}

}  // namespace hso_tools
