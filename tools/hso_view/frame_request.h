// One frame as the page asks for it: the view, the image size and the rendering settings, read
// and range-checked from the query string into hso-render's own options (RenderOptions, so the
// camera and the render desc are made by the same code as hso-render's); and the hso-render
// command line that renders the same frame, bit for bit (the page shows it, the tests run it).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/core/render_options.h"

namespace hso_view {

// The most pixels a side the page may ask for: a 4096^2 frame is already 64 MiB of RGBA8.
constexpr uint32_t kMaxFrameSide = 4096;

enum class FrameEncoding { png, jpeg };

struct FrameRequest {
    // az el dist panx pany w h step shade view clip crop mode labelopacity, as hso-render's
    // --azimuth ... --mode --label-opacity, from hso-render's defaults
    hso_tools::RenderOptions scene;
    FrameEncoding encoding = FrameEncoding::png;
};

// What the server knows of the volume that a request is checked against.
struct VolumeShape {
    uint32_t dims[3] = {1, 1, 1};
    bool labels = false;  // hso-view --labels: a label map, coloured by a label table
};

// The query parameters (az, el, dist, panx, pany, w, h, step, shade=0|1, format=png|jpeg,
// view=anterior|..., mode=composite|mip|minip, clip=NX,NY,NZ,D;... (up to 6 planes),
// crop=X0,X1,Y0,Y1,Z0,Z1, labelopacity=S); a missing one keeps hso-render's default. Throws
// hso_tools::UsageError naming the parameter for an unknown or repeated one, a value out of
// hso-render's range, or a combination hso-render refuses (shading or labels with a projection).
FrameRequest parse_frame_request(const std::multimap<std::string, std::string> &params, const VolumeShape &shape);

// What the command needs besides the frame: how hso-view was told to read the volume.
struct VolumeSource {
    std::vector<std::string> args;  // the volume path, then --dims/--type/--spacing as given
    uint32_t threads = hso_tools::RenderOptions().threads;
    bool labels = false;            // the command takes --labels TABLE instead of --tf
};

// "hso-render VOLUME ... --tf TF_FILE ... -o OUT" (or --labels TF_FILE for a label map): each
// number printed as the shortest text that reads back as the same value, so hso-render renders
// exactly the frame hso-view did. Arguments are quoted for a POSIX shell where they need it.
std::string render_command(const FrameRequest &frame, const VolumeSource &source, const std::string &tf_file,
                           const std::string &output);

// The argument as one POSIX shell word ('...' unless it is plainly safe).
std::string shell_word(const std::string &arg);

}  // namespace hso_view
