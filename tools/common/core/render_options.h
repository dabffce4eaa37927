// The command-line options that describe one scene — volume, transfer function, camera, image
// and rendering settings — shared by hso-render, hso-render-mpi and hso-view (its command line
// and the page's frame requests), so they take the same words for the same things, start from
// the same defaults and turn them into the same camera and render desc.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "common/core/cli.h"
#include "common/core/engine_session.h"
#include "common/core/scene_transfer_function.h"
#include "hso/hso.h"
#include "common/core/volume.h"

namespace hso_tools {

// Bounds the work of one frame. A legitimate render takes far less (a 4096^2 image at step
// 0.25 through a 1024^3 volume, unterminated: ~7e10), while a needle volume seen end on at step
// 1/1024 takes 1e13 and more.
constexpr uint64_t kDefaultMaxSamples = 100000000000ull;

struct RenderOptions {
    std::string volume_path, tf, output;
    std::string colormap;                    // --colormap ("" = none)
    bool has_window = false, has_level = false;
    double window = 0, level = 0;            // --window W --level L
    VolumeOverrides overrides;
    bool opaque = false, ortho = false, shade = false, json = false, quiet = false, jitter = true;
    std::vector<std::array<float, 4>> clip_planes;
    bool crop = false;
    uint32_t crop_box[6] = {0, 0, 0, 0, 0, 0};
    double azimuth = 0, elevation = 20, distance = 1.5, fov = 30, pan[2] = {0, 0};
    bool has_elevation = false, has_up = false;
    bool index_orbit = false;  // --index-orbit: the orbit of earlier versions (hso-bench's scenes)
    std::string view;  // --view: "" = the orbit's default base
    double up[3] = {0, 0, 0};
    uint32_t width = 512, height = 512, frames = 1, levels = 0, threads = 2;
    float step = 0.5f, termination = 0.99f, background[4] = {0, 0, 0, 1};
    // The engine's default: the octree with exact leaps (the fastest exact choice that needs no
    // distance-map build), or none for a projection of dense data (hso.h, hso_accelerator).
    hso_accelerator accel = HSO_ACCEL_DEFAULT;
    hso_leap leap = HSO_LEAP_EXACT;
    hso_resume resume = HSO_RESUME_DEFAULT;  // the engine picks the fastest (up-one)
    hso_simd simd = HSO_SIMD_AUTO;
    uint64_t max_samples = kDefaultMaxSamples;
    bool has_termination = false;  // --termination given (brick rendering defaults it to 1)
    // hso-render's and hso-view's (hso-render-mpi composites, and takes no label map).
    hso_mode mode = HSO_MODE_COMPOSITE;  // --mode composite|mip|minip
    std::string labels;                  // --labels FILE: the volume is a label map ("" = it is not)
    double label_opacity = 1.0;          // --label-opacity S
    // Bricks (hso-render --max-memory, hso-render-mpi): --cut voxels|work ("" = the tool's
    // default) and --temp-dir DIR for a compressed file's decoded copy ("" = $TMPDIR or /tmp).
    std::string cut, temp_dir;
};

// The value of an option that names one of `choices`; UsageError listing them otherwise.
template <class E>
E pick(const std::string &option, const std::string &value,
       std::initializer_list<std::pair<const char *, E>> choices) {
    std::string names;
    for (const auto &c : choices) {
        if (value == c.first) return c.second;
        names += names.empty() ? c.first : std::string("|") + c.first;
    }
    throw UsageError(option + ": '" + value + "' is not one of " + names);
}

// Reads `option` (and its values) into *o if it is a scene option or the volume path; false if
// it is neither (the tool's own options, or an unknown one).
bool read_render_option(ArgReader &r, const std::string &option, RenderOptions *o);
// After the last option: a volume was given, the view's elevation default, the up refused along
// the view. Throws UsageError.
void finish_render_options(RenderOptions *o);

// What an orbit of `volume` turns about: --view and --up when given (view "" and up null: not
// given); else, for a dataset of ../shared/data whose file gives no orientation, the base that
// shows it upright (DatasetInfo::eye and up); else the world's x and z (OrbitBase's default).
// Throws UsageError as orbit_base does.
OrbitBase scene_orbit_base(const VolumeFile &volume, const std::string &view, const double *up);

// The transfer-function choice of the options (--tf, --opaque, --colormap, --window, --level)
// for a render in `mode`.
TransferChoice transfer_choice(const RenderOptions &o, hso_mode mode);

// The orbit camera the options describe for `volume` (the whole volume: its dims, spacing and
// orientation), at `azimuth` degrees, panned.
hso_camera render_camera(const RenderOptions &o, const VolumeFile &volume, double azimuth);

// The note hso-render prints for --view on a volume whose file gives no orientation; "" if none.
std::string view_note(const RenderOptions &o, const VolumeFile &volume);
// The render desc of the options with `camera`.
hso_render_desc render_desc(const RenderOptions &o, const hso_camera &camera);

// Throws ToolError for HSO_ERROR_WORK_LIMIT with the --max-samples hint, for
// HSO_ERROR_INVALID_CAMERA with degenerate_camera_cause(volume), else as check().
void check_render(hso_status s, uint64_t max_samples, const VolumeFile &volume);
// The tools aim every camera at the volume's box, so the engine finds one degenerate only when
// floats cannot hold it apart from its target: the file placed the volume too far away. Names
// the file, its header field and the volume's centre; "" when the file gave no orientation.
std::string degenerate_camera_cause(const VolumeFile &volume);

const char *accel_name(hso_accelerator a);
const char *resume_name(hso_resume r);
double median(std::vector<double> v);

}  // namespace hso_tools
