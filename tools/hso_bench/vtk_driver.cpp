#include "vtk_driver.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "child_process.h"
#include "common/core/tool_error.h"
#include "peer_process.h"

namespace hso_bench {
namespace {

constexpr const char *kPython = "/usr/bin/python3";   // Debian's: the one python3-vtk9 installs into
constexpr const char *kDriver = "vtk_peer.py";
constexpr const char *kInstall = "install the VTK peer with: apt-get install python3-vtk9 xvfb";

// vtk_peer.py beside the binary (an install) or in the source tree this build came from.
std::string script_path() {
    const std::string beside = executable_directory() + "/vtk_peer.py";
    if (std::filesystem::exists(beside)) return beside;
    const std::string source = HSO_BENCH_VTK_PEER_SCRIPT;
    return std::filesystem::exists(source) ? source : "";
}

}  // namespace

std::string vtk_unavailable_reason() {
    if (script_path().empty())
        return std::string("vtk_peer.py is neither beside hso-bench nor at ") + HSO_BENCH_VTK_PEER_SCRIPT;
    if (access(kPython, X_OK) != 0) return std::string(kPython) + " is missing; " + kInstall;
    if (on_path("xvfb-run").empty()) return std::string("xvfb-run is not on PATH; ") + kInstall;
    const std::string timeout = on_path("timeout");
    if (timeout.empty()) return "timeout (coreutils) is not on PATH";
    const ProcessResult r = run_process({timeout, "60", kPython, "-c", "import vtk, numpy"});
    if (r.exit_code != 0)
        return std::string(kPython) + " cannot import vtk and numpy (" +
               (r.err.empty() ? "exit status " + std::to_string(r.exit_code) : r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1)) +
               "); " + kInstall;
    return "";
}

VtkRun run_vtk_peer(const std::string &scene_json, unsigned size, unsigned timeout_s) {
    TempDir dir;
    const std::string scene_path = dir.path + "/scene.json";
    write_text_file(scene_path, scene_json);
    // timeout kills a hung driver (or X server); -a picks a free display, so runs never collide.
    const std::vector<std::string> argv{on_path("timeout"), "--kill-after=10", std::to_string(timeout_s),
                                        on_path("xvfb-run"), "-a", kPython, script_path(), scene_path, dir.path};
    const ProcessResult r = run_process(argv);
    if (r.exit_code == 124 || r.exit_code == 137)
        throw hso_tools::ToolError("vtk_peer.py did not finish within " + std::to_string(timeout_s) +
                                   " s (killed); its standard error: " + r.err);
    if (r.exit_code != 0)
        throw hso_tools::ToolError("vtk_peer.py failed (exit status " + std::to_string(r.exit_code) + "): " + r.err);
    VtkRun run;
    run.vtk_version = json_string(r.out, "vtk_version");
    const size_t floats = size_t(size) * size * 4;
    for (size_t i = 0;; ++i) {
        const std::string tag = "\"step\": ";
        size_t at = 0;
        for (size_t k = 0; k <= i && at != std::string::npos; ++k) {
            at = r.out.find(tag, at);
            if (at != std::string::npos) at += tag.size();
        }
        if (at == std::string::npos) break;
        VtkStepResult s;
        s.step = std::strtod(r.out.c_str() + at, nullptr);
        s.frame_ms = json_number_array(r.out, "frame_ms", i, kDriver);
        s.raycast_ms = json_number_array(r.out, "raycast_ms", i, kDriver);
        const std::vector<unsigned char> bytes =
            read_driver_file(dir.path + "/step_" + std::to_string(i) + ".f32", floats * sizeof(float), kDriver);
        s.image.resize(floats);
        std::memcpy(s.image.data(), bytes.data(), bytes.size());
        run.steps.push_back(std::move(s));
    }
    if (run.steps.empty()) throw hso_tools::ToolError("vtk_peer.py printed no steps: " + r.out + r.err);
    return run;
}

}  // namespace hso_bench
