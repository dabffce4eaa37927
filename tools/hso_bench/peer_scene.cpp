#include "peer_scene.h"

#include <cmath>
#include <cstdio>

#include "common/core/json_writer.h"

namespace hso_bench {
namespace {

// hso's Blinn-Phong headlight (engine/src/integrate/integrate.h: kAmbient, kDiffuse, kSpecular, shininess
// 32). Copied, not included: the engine's internals are not the tools' API.
constexpr double kAmbient = 0.25, kDiffuse = 0.75, kSpecular = 0.3, kSpecularPower = 32;

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string vec3(const double v[3]) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

}  // namespace

VtkCamera vtk_camera(const hso_camera &c, const hso_tools::VolumeFile &v) {
    VtkCamera out{};
    double diag2 = 0;
    for (int a = 0; a < 3; ++a) {
        out.position[a] = c.position[a];
        out.focal_point[a] = c.target[a];
        out.view_up[a] = c.up[a];
        const double extent = double(v.dims[a]) * v.spacing[a];   // the box [-0.5, dims - 0.5] * spacing
        diag2 += extent * extent;
    }
    out.view_angle = c.fov_y_degrees == 0.0f ? 30.0 : double(c.fov_y_degrees);
    out.parallel = c.projection == HSO_PROJECTION_ORTHOGRAPHIC;
    out.parallel_scale = 0.5 * (c.view_height == 0.0f ? std::sqrt(diag2) : double(c.view_height));
    return out;
}

double opacity_unit_distance(const hso_tools::VolumeFile &v) {
    return std::fmin(v.spacing[0], std::fmin(v.spacing[1], v.spacing[2]));
}

std::string peer_scene_json(const hso_tools::VolumeFile &v, const std::vector<hso_tools::ControlPoint> &points,
                            const hso_camera &camera, const PeerScene &s) {
    const VtkCamera c = vtk_camera(camera, v);
    const double spacing[3] = {v.spacing[0], v.spacing[1], v.spacing[2]};
    std::string j = "{\n";
    j += "  \"volume\": {\"path\": " + hso_tools::json_escape(v.path) + ", \"dims\": [" + std::to_string(v.dims[0]) +
         ", " + std::to_string(v.dims[1]) + ", " + std::to_string(v.dims[2]) + "], \"type\": \"" +
         (v.type == HSO_VOXEL_UINT8 ? "uint8" : "uint16") + "\", \"spacing\": " + vec3(spacing) + "},\n";
    j += "  \"control_points\": [";
    for (size_t i = 0; i < points.size(); ++i) {
        const hso_tools::ControlPoint &p = points[i];
        j += std::string(i ? ", " : "") + "[" + num(p.scalar) + ", " + num(p.rgba[0]) + ", " + num(p.rgba[1]) + ", " +
             num(p.rgba[2]) + ", " + num(p.rgba[3]) + "]";
    }
    j += "],\n";
    j += "  \"opacity_unit_distance\": " + num(opacity_unit_distance(v)) + ",\n";
    j += "  \"shading\": {\"enabled\": " + std::string(s.shade ? "true" : "false") + ", \"ambient\": " + num(kAmbient) +
         ", \"diffuse\": " + num(kDiffuse) + ", \"specular\": " + num(kSpecular) +
         ", \"specular_power\": " + num(kSpecularPower) + "},\n";
    j += "  \"camera\": {\"position\": " + vec3(c.position) + ", \"focal_point\": " + vec3(c.focal_point) +
         ", \"view_up\": " + vec3(c.view_up) + ", \"view_angle\": " + num(c.view_angle) +
         ", \"parallel\": " + (c.parallel ? "true" : "false") + ", \"parallel_scale\": " + num(c.parallel_scale) + "},\n";
    j += "  \"size\": " + std::to_string(s.size) + ", \"threads\": " + std::to_string(s.threads) + ", \"mapper\": \"" +
         s.mapper + "\",\n";
    j += "  \"steps\": [";
    for (size_t i = 0; i < s.steps.size(); ++i) j += (i ? ", " : "") + num(s.steps[i]);
    j += "], \"warmup\": " + std::to_string(s.warmup) + ", \"frames\": " + std::to_string(s.frames) + "\n}\n";
    return j;
}

}  // namespace hso_bench
