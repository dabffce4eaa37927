#include "volpack_driver.h"

#include <cstdio>
#include <filesystem>

#include "child_process.h"
#include "common/core/tool_error.h"
#include "peer_process.h"

namespace hso_bench {
namespace {

constexpr const char *kDriver = "hso-volpack-peer";

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string vec3(const float v[3]) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

}  // namespace

std::string volpack_driver_beside_me() {
    const std::string path = executable_directory() + "/" + kDriver;
    return std::filesystem::exists(path) ? path : "";
}

std::string volpack_unavailable_reason(const std::string &driver) {
    if (driver.empty())
        return std::string(kDriver) + " was not built beside hso-bench (install libvolpack1-dev, then "
                                      "configure and build again)";
    if (!std::filesystem::exists(driver)) return driver + " does not exist";
    if (on_path("timeout").empty()) return "timeout (coreutils) is not on PATH";
    return "";
}

std::string volpack_scene_text(const hso_tools::VolumeFile &v, const hso_tools::TransferTable &table,
                               const hso_camera &camera, const VolpackSettings &s) {
    if (camera.projection != HSO_PROJECTION_ORTHOGRAPHIC)
        throw hso_tools::ToolError("VolPack renders orthographic views only");
    if (v.type != HSO_VOXEL_UINT8 && v.type != HSO_VOXEL_UINT16)
        throw hso_tools::ToolError(v.path + ": VolPack's driver takes uint8 and uint16 volumes");
    const float spacing[3] = {v.spacing[0], v.spacing[1], v.spacing[2]};
    std::string t = "# hso-bench's scene for hso-volpack-peer\n";
    t += "volume " + v.path + "\n";
    t += "dims " + std::to_string(v.dims[0]) + " " + std::to_string(v.dims[1]) + " " + std::to_string(v.dims[2]) + "\n";
    t += std::string("type ") + (v.type == HSO_VOXEL_UINT8 ? "uint8" : "uint16") + "\n";
    t += "spacing " + vec3(spacing) + "\n";
    t += "image " + std::to_string(s.size) + " " + std::to_string(s.size) + "\n";
    t += "position " + vec3(camera.position) + "\ntarget " + vec3(camera.target) + "\nup " + vec3(camera.up) + "\n";
    t += "view_height " + num(camera.view_height) + "\n";
    t += "termination " + num(s.termination) + "\n";
    t += "frames " + std::to_string(s.warmup) + " " + std::to_string(s.frames) + "\n";
    t += "classifications " + std::to_string(s.classifications) + "\n";
    const size_t entries = table.rgba.size() / 4;
    t += "table " + std::to_string(entries) + " " + num(table.lo) + " " + num(table.hi) + "\n";
    for (size_t i = 0; i < entries; ++i) {
        char line[128];
        std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", table.rgba[i * 4], table.rgba[i * 4 + 1],
                      table.rgba[i * 4 + 2], table.rgba[i * 4 + 3]);
        t += line;
    }
    return t;
}

VolpackRun run_volpack_peer(const std::string &driver, const std::string &scene_text, uint32_t size,
                            unsigned timeout_s) {
    TempDir dir;
    const std::string scene_path = dir.path + "/scene.txt";
    write_text_file(scene_path, scene_text);
    const std::vector<std::string> argv{on_path("timeout"), "--kill-after=10", std::to_string(timeout_s), driver,
                                        scene_path, dir.path};
    const ProcessResult r = run_process(argv);
    if (r.exit_code == 124 || r.exit_code == 137)
        throw hso_tools::ToolError(std::string(kDriver) + " did not finish within " + std::to_string(timeout_s) +
                                   " s (killed); its standard error: " + r.err);
    if (r.exit_code != 0)
        throw hso_tools::ToolError(std::string(kDriver) + " failed (exit status " + std::to_string(r.exit_code) +
                                   "): " + r.err);
    VolpackRun run;
    run.version = json_string(r.out, "volpack_version");
    run.principal_axis = json_string(r.out, "principal_axis");
    run.opacity_exponent = json_number(r.out, "opacity_exponent");
    run.classified_bytes = uint64_t(json_number(r.out, "classified_bytes"));
    run.octree_ms = json_number(r.out, "octree_ms");
    run.classify_ms = json_number_array(r.out, "classify_ms", 0, kDriver);
    run.render_ms = json_number_array(r.out, "render_ms", 0, kDriver);
    const size_t bytes = size_t(size) * size * 4;
    const std::vector<unsigned char> pixels = read_driver_file(dir.path + "/image.rgba8", bytes, kDriver);
    run.image.resize(bytes);
    run.midpoint.resize(bytes);
    for (size_t i = 0; i < bytes; ++i) {
        run.image[i] = float(pixels[i]) / 255.0f;
        run.midpoint[i] = pixels[i] ? (float(pixels[i]) + 0.5f) / 255.0f : 0.0f;
    }
    return run;
}

}  // namespace hso_bench
