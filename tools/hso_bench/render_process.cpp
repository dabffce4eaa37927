#include "render_process.h"

#include <cstdlib>

#include "child_process.h"
#include "common/core/tool_error.h"

namespace hso_bench {
namespace {

// The value after "key": in hso-render's JSON (its JsonWriter writes `"key": value`, and the
// keys read here occur once). Empty if absent.
std::string raw_value(const std::string &json, const std::string &key) {
    const std::string tag = "\"" + key + "\": ";
    const size_t at = json.find(tag);
    if (at == std::string::npos) return "";
    const size_t from = at + tag.size();
    if (from < json.size() && json[from] == '"') {
        const size_t end = json.find('"', from + 1);
        return end == std::string::npos ? "" : json.substr(from + 1, end - from - 1);
    }
    const size_t end = json.find_first_of(",}]", from);
    return json.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

}  // namespace

RenderProcess run_render_process(const std::string &binary, const std::vector<std::string> &args) {
    std::vector<std::string> argv{binary};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = run_process(argv);
    std::string command;
    for (const std::string &a : argv) command += (command.empty() ? "" : " ") + a;
    if (r.exit_code != 0)
        throw hso_tools::ToolError(command + ": exit status " + std::to_string(r.exit_code) + ": " + r.err);
    const std::string median = raw_value(r.out, "render_median");
    char *end = nullptr;
    const double ms = median.empty() ? 0.0 : std::strtod(median.c_str(), &end);
    if (median.empty() || end == median.c_str() || !(ms > 0.0))
        throw hso_tools::ToolError(command + ": no timings_ms.render_median in its output");
    const auto stat = [&](const char *key) {
        const std::string v = raw_value(r.out, key);
        return v.empty() ? 0.0 : std::strtod(v.c_str(), nullptr);
    };
    return RenderProcess{ms, raw_value(r.out, "simd"), stat("rays_hit"), stat("samples"), stat("runs"),
                         stat("node_visits")};
}

}  // namespace hso_bench
