#include "vtk_driver.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "child_process.h"
#include "common/tool_error.h"

namespace hso_bench {
namespace {

constexpr const char *kPython = "/usr/bin/python3";   // Debian's: the one python3-vtk9 installs into
constexpr const char *kInstall = "install the VTK peer with: apt-get install python3-vtk9 xvfb";

// A program on PATH, "" if none.
std::string on_path(const std::string &name) {
    const char *path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
        if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return "";
}

// vtk_peer.py beside the binary (an install) or in the source tree this build came from.
std::string script_path() {
    const std::string beside = executable_directory() + "/vtk_peer.py";
    if (std::filesystem::exists(beside)) return beside;
    const std::string source = HSO_BENCH_VTK_PEER_SCRIPT;
    return std::filesystem::exists(source) ? source : "";
}

// The numbers of the array after the n-th (0-based) "key": in the driver's JSON, which
// json.dumps writes as `"key": [1.5, 2.0]`.
std::vector<double> number_array(const std::string &json, const std::string &key, size_t n) {
    const std::string tag = "\"" + key + "\": [";
    size_t at = 0;
    for (size_t i = 0; i <= n; ++i) {
        at = json.find(tag, at);
        if (at == std::string::npos) throw hso_tools::ToolError("vtk_peer.py: no " + key + " in its output");
        at += tag.size();
    }
    std::vector<double> out;
    const size_t end = json.find(']', at);
    std::stringstream items(json.substr(at, end - at));
    std::string item;
    while (std::getline(items, item, ','))
        if (item.find_first_not_of(" ") != std::string::npos) out.push_back(std::strtod(item.c_str(), nullptr));
    return out;
}

std::string string_value(const std::string &json, const std::string &key) {
    const std::string tag = "\"" + key + "\": \"";
    const size_t at = json.find(tag);
    if (at == std::string::npos) return "";
    const size_t from = at + tag.size();
    return json.substr(from, json.find('"', from) - from);
}

std::vector<float> read_f32(const std::string &path, size_t floats) {
    std::ifstream in(path, std::ios::binary);
    std::vector<float> v(floats);
    in.read(reinterpret_cast<char *>(v.data()), std::streamsize(floats * sizeof(float)));
    if (!in || in.gcount() != std::streamsize(floats * sizeof(float)))
        throw hso_tools::ToolError("vtk_peer.py: its image " + path + " is missing or short");
    return v;
}

// A temporary directory removed with everything in it when the run is over.
struct TempDir {
    std::string path;
    TempDir() {
        char tmpl[] = "/tmp/hso-bench-vtk-XXXXXX";
        if (!mkdtemp(tmpl)) throw hso_tools::ToolError("cannot create a temporary directory in /tmp");
        path = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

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
    {
        std::ofstream f(scene_path);
        f << scene_json;
        if (!f) throw hso_tools::ToolError("cannot write " + scene_path);
    }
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
    run.vtk_version = string_value(r.out, "vtk_version");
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
        s.frame_ms = number_array(r.out, "frame_ms", i);
        s.raycast_ms = number_array(r.out, "raycast_ms", i);
        s.image = read_f32(dir.path + "/step_" + std::to_string(i) + ".f32", floats);
        run.steps.push_back(std::move(s));
    }
    if (run.steps.empty()) throw hso_tools::ToolError("vtk_peer.py printed no steps: " + r.out + r.err);
    return run;
}

}  // namespace hso_bench
