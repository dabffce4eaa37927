#include "frame_request.h"

#include <charconv>
#include <cmath>

#include "common/core/cli.h"
#include "common/core/orientation.h"
#include "common/core/tool_error.h"

namespace hso_view {

using hso_tools::UsageError;

namespace {

template <class T>
std::string shortest(T v) {
    char text[64];
    const auto r = std::to_chars(text, text + sizeof text, v);
    return std::string(text, r.ptr);
}

std::vector<std::string> split(const std::string &text, char sep) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t cut; (cut = text.find(sep, start)) != std::string::npos; start = cut + 1)
        parts.push_back(text.substr(start, cut - start));
    parts.push_back(text.substr(start));
    return parts;
}

const char *mode_name(hso_mode m) { return m == HSO_MODE_MIP ? "mip" : m == HSO_MODE_MINIP ? "minip" : "composite"; }

}  // namespace

FrameRequest parse_frame_request(const std::multimap<std::string, std::string> &params, const VolumeShape &shape) {
    FrameRequest f;
    hso_tools::RenderOptions &o = f.scene;
    o.has_elevation = true;  // the page always orbits from its own elevation (20 unless it says)
    for (auto it = params.begin(); it != params.end(); ++it) {
        const std::string &key = it->first, &text = it->second;
        if (params.count(key) > 1) throw UsageError("parameter '" + key + "' is given more than once");
        const std::string what = "parameter '" + key + "'";
        // The ranges are hso-render's, so every frame the page gets has a command that works.
        if (key == "az") o.azimuth = hso_tools::parse_number(text, what, -1e6, 1e6);
        else if (key == "el") o.elevation = hso_tools::parse_number(text, what, -1e6, 1e6);
        else if (key == "dist") o.distance = hso_tools::parse_number(text, what, 1e-3, 1e4);
        else if (key == "panx") o.pan[0] = hso_tools::parse_number(text, what, -1e3, 1e3);
        else if (key == "pany") o.pan[1] = hso_tools::parse_number(text, what, -1e3, 1e3);
        else if (key == "w") o.width = hso_tools::parse_integer(text, what, 1, kMaxFrameSide);
        else if (key == "h") o.height = hso_tools::parse_integer(text, what, 1, kMaxFrameSide);
        else if (key == "step") o.step = float(hso_tools::parse_number(text, what, 1.0 / 1024, 64));
        else if (key == "shade") o.shade = hso_tools::parse_integer(text, what, 0, 1) == 1;
        else if (key == "view") {
            double eye[3], up[3];
            if (!hso_tools::anatomical_view(text, eye, up))
                throw UsageError(what + ": '" + text + "' is not one of anterior|posterior|left|right|superior|inferior");
            o.view = text;
        } else if (key == "mode")
            o.mode = hso_tools::pick<hso_mode>(what, text, {{"composite", HSO_MODE_COMPOSITE}, {"mip", HSO_MODE_MIP},
                                                            {"minip", HSO_MODE_MINIP}});
        else if (key == "clip") {
            const std::vector<std::string> planes = split(text, ';');
            if (planes.size() > HSO_MAX_CLIP_PLANES)
                throw UsageError(what + ": at most " + std::to_string(HSO_MAX_CLIP_PLANES) + " planes");
            for (const std::string &plane : planes) {
                const std::vector<double> p = hso_tools::parse_list(plane, ',', 4, what, -1e30, 1e30);
                if (p[0] == 0 && p[1] == 0 && p[2] == 0) throw UsageError(what + ": a plane's normal is zero");
                o.clip_planes.push_back({float(p[0]), float(p[1]), float(p[2]), float(p[3])});
            }
        } else if (key == "crop") {
            const std::vector<double> box = hso_tools::parse_list(text, ',', 6, what, 0, HSO_MAX_DIM - 1);
            for (int axis = 0; axis < 3; ++axis) {
                const double first = box[size_t(2 * axis)], last = box[size_t(2 * axis + 1)];
                if (first != std::floor(first) || last != std::floor(last))
                    throw UsageError(what + " takes whole voxel numbers");
                if (first > last || last >= shape.dims[axis])
                    throw UsageError(what + ": " + "xyz"[axis] + " voxels " + shortest(first) + " .. " +
                                     shortest(last) + " are not within 0 .. " + std::to_string(shape.dims[axis] - 1));
                o.crop_box[2 * axis] = uint32_t(first);
                o.crop_box[2 * axis + 1] = uint32_t(last);
            }
            o.crop = true;
        } else if (key == "labelopacity") {
            if (!shape.labels) throw UsageError(what + " is for label maps (hso-view --labels FILE)");
            o.label_opacity = hso_tools::parse_number(text, what, 0, 1e6);
        } else if (key == "format") {
            if (text == "png") f.encoding = FrameEncoding::png;
            else if (text == "jpeg") f.encoding = FrameEncoding::jpeg;
            else throw UsageError(what + ": '" + text + "' is not png or jpeg");
        } else throw UsageError("unknown parameter '" + key + "'");
    }
    // hso-render refuses these too.
    if (o.mode != HSO_MODE_COMPOSITE && o.shade)
        throw UsageError(std::string("mode ") + mode_name(o.mode) + " takes no shading (a projection has no lighting)");
    if (o.mode != HSO_MODE_COMPOSITE && shape.labels)
        throw UsageError(std::string("mode ") + mode_name(o.mode) + ": a label map is composited (labels have no order to project)");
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
    const hso_tools::RenderOptions &o = f.scene;
    std::string cmd = "hso-render";
    for (const std::string &a : source.args) cmd += " " + shell_word(a);
    cmd += (source.labels ? " --labels " : " --tf ") + shell_word(tf_file);
    if (source.labels && o.label_opacity != hso_tools::RenderOptions().label_opacity)
        cmd += " --label-opacity " + shortest(o.label_opacity);
    if (o.mode != HSO_MODE_COMPOSITE) cmd += std::string(" --mode ") + mode_name(o.mode);
    if (!o.view.empty()) cmd += " --view " + o.view;
    cmd += " --azimuth " + shortest(o.azimuth) + " --elevation " + shortest(o.elevation) + " --distance " +
           shortest(o.distance);
    if (o.pan[0] != 0.0 || o.pan[1] != 0.0) cmd += " --pan " + shortest(o.pan[0]) + " " + shortest(o.pan[1]);
    cmd += " --size " + std::to_string(o.width) + "x" + std::to_string(o.height);
    cmd += " --step " + shortest(o.step);
    if (o.shade) cmd += " --shade";
    for (const auto &p : o.clip_planes)
        cmd += " --clip " + shortest(p[0]) + " " + shortest(p[1]) + " " + shortest(p[2]) + " " + shortest(p[3]);
    if (o.crop) {
        cmd += " --crop";
        for (uint32_t c : o.crop_box) cmd += " " + std::to_string(c);
    }
    cmd += " --threads " + std::to_string(source.threads);
    cmd += " -o " + shell_word(output);
    return cmd;
}

}  // namespace hso_view
