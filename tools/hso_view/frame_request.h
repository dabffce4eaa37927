// One frame as the page asks for it: the view, the image size and the rendering settings, read
// and range-checked from the query string; and the hso-render command line that renders the
// same frame, bit for bit (the page shows it, the browser test runs it).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hso_view {

// The most pixels a side the page may ask for: a 4096^2 frame is already 64 MiB of RGBA8.
constexpr uint32_t kMaxFrameSide = 4096;

enum class FrameEncoding { png, jpeg };

struct FrameRequest {
    // The orbit camera of hso-render: degrees, bounding-box diagonals, image heights.
    double azimuth = 0, elevation = 20, distance = 1.5, pan_x = 0, pan_y = 0;
    uint32_t width = 512, height = 512;
    double step = 0.5;  // reference voxels, as hso-render's --step
    bool shade = false;
    FrameEncoding encoding = FrameEncoding::png;
};

// The query parameters (az, el, dist, panx, pany, w, h, step, shade=0|1, format=png|jpeg); a
// missing one keeps its default. Throws hso_tools::UsageError naming the parameter for an
// unknown or repeated one, or a value out of hso-render's range.
FrameRequest parse_frame_request(const std::multimap<std::string, std::string> &params);

// What the command needs besides the frame: how hso-view was told to read the volume.
struct VolumeSource {
    std::vector<std::string> args;  // the volume path, then --dims/--type/--spacing as given
    uint32_t threads = 2;
};

// "hso-render VOLUME ... --tf TF_FILE ... -o OUT": each number printed as the shortest text
// that reads back as the same double, so hso-render renders exactly the frame hso-view did.
// Arguments are quoted for a POSIX shell where they need it.
std::string render_command(const FrameRequest &frame, const VolumeSource &source, const std::string &tf_file,
                           const std::string &output);

// The argument as one POSIX shell word ('...' unless it is plainly safe).
std::string shell_word(const std::string &arg);

}  // namespace hso_view
