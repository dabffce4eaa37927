#include "frame_request.h"

#include <charconv>
#include <cmath>

#include "common/cli.h"
#include "common/tool_error.h"

namespace hso_view {

using hso_tools::UsageError;

namespace {

std::string shortest(double v) {
    char text[64];
    const auto r = std::to_chars(text, text + sizeof text, v);
    return std::string(text, r.ptr);
}

}  // namespace

FrameRequest parse_frame_request(const std::multimap<std::string, std::string> &params) {
    FrameRequest f;
    for (auto it = params.begin(); it != params.end(); ++it) {
        const std::string &key = it->first, &text = it->second;
        if (params.count(key) > 1) throw UsageError("parameter '" + key + "' is given more than once");
        const std::string what = "parameter '" + key + "'";
        // The ranges are hso-render's, so every frame the page gets has a command that works.
        if (key == "az") f.azimuth = hso_tools::parse_number(text, what, -1e6, 1e6);
        else if (key == "el") f.elevation = hso_tools::parse_number(text, what, -1e6, 1e6);
        else if (key == "dist") f.distance = hso_tools::parse_number(text, what, 1e-3, 1e4);
        else if (key == "panx") f.pan_x = hso_tools::parse_number(text, what, -1e3, 1e3);
        else if (key == "pany") f.pan_y = hso_tools::parse_number(text, what, -1e3, 1e3);
        else if (key == "w") f.width = hso_tools::parse_integer(text, what, 1, kMaxFrameSide);
        else if (key == "h") f.height = hso_tools::parse_integer(text, what, 1, kMaxFrameSide);
        else if (key == "step") f.step = hso_tools::parse_number(text, what, 1.0 / 1024, 64);
        else if (key == "shade") f.shade = hso_tools::parse_integer(text, what, 0, 1) == 1;
        else if (key == "format") {
            if (text == "png") f.encoding = FrameEncoding::png;
            else if (text == "jpeg") f.encoding = FrameEncoding::jpeg;
            else throw UsageError(what + ": '" + text + "' is not png or jpeg");
        } else throw UsageError("unknown parameter '" + key + "'");
    }
    return f;
}

std::string shell_word(const std::string &arg) {
    bool plain = !arg.empty();
    for (char c : arg)
        plain = plain && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                          std::string("_-./=:,+%@").find(c) != std::string::npos);
    if (plain) return arg;
    std::string quoted = "'";
    for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

std::string render_command(const FrameRequest &f, const VolumeSource &source, const std::string &tf_file,
                           const std::string &output) {
    std::string cmd = "hso-render";
    for (const std::string &a : source.args) cmd += " " + shell_word(a);
    cmd += " --tf " + shell_word(tf_file);
    cmd += " --azimuth " + shortest(f.azimuth) + " --elevation " + shortest(f.elevation) + " --distance " +
           shortest(f.distance);
    if (f.pan_x != 0.0 || f.pan_y != 0.0) cmd += " --pan " + shortest(f.pan_x) + " " + shortest(f.pan_y);
    cmd += " --size " + std::to_string(f.width) + "x" + std::to_string(f.height);
    cmd += " --step " + shortest(f.step);
    if (f.shade) cmd += " --shade";
    cmd += " --threads " + std::to_string(source.threads);
    cmd += " -o " + shell_word(output);
    return cmd;
}

}  // namespace hso_view
