#include "frame_renderer.h"

#include "common/image_encode.h"
#include "common/render_options.h"
#include "common/tool_error.h"
#include "common/transfer_function_file.h"

namespace hso_view {

using hso_tools::ToolError;

namespace {

// hso-render's limit (about five minutes on two cores): a frame asked for with absurd settings
// stops with an error instead of holding the engine.
constexpr uint64_t kMaxSamples = 100000000000ull;

}  // namespace

FrameRenderer::FrameRenderer(const hso_tools::VolumeFile &volume, uint32_t threads, const hso_tools::OrbitBase &base)
    : volume_(volume), session_(volume, threads, 0, false), base_(base) {}

uint64_t FrameRenderer::take_ticket_and_cancel_older() {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (in_flight_cancel_) __atomic_store_n(in_flight_cancel_, 1u, __ATOMIC_RELEASE);
    return ++ticket_;
}

void FrameRenderer::cancel_all() { take_ticket_and_cancel_older(); }

FrameRenderer::Status FrameRenderer::status() const {
    std::lock_guard<std::mutex> lock(state_mutex_);
    return Status{in_flight_cancel_ != nullptr, rendered_, superseded_};
}

bool FrameRenderer::render(const FrameRequest &f, const std::string &tf_text, EncodedFrame *out) {
    const uint64_t ticket = take_ticket_and_cancel_older();
    // Parsed before waiting for the engine, so a bad function is refused at once; it is the
    // request's fault (UsageError), not the renderer's.
    std::vector<hso_tools::ControlPoint> points;
    try {
        points = hso_tools::parse_transfer_function(tf_text, "the page's transfer function");
    } catch (const ToolError &e) {
        throw hso_tools::UsageError(e.what());
    }

    std::lock_guard<std::mutex> engine_lock(engine_mutex_);
    uint32_t cancel = 0;  // set by a newer request while this one renders
    {
        std::lock_guard<std::mutex> lock(state_mutex_);
        // A newer request took a ticket while this one waited: it would only cancel this frame.
        if (ticket != ticket_) {
            ++superseded_;
            return false;
        }
        in_flight_cancel_ = &cancel;
    }
    struct Unregister {
        FrameRenderer *r;
        ~Unregister() {
            std::lock_guard<std::mutex> lock(r->state_mutex_);
            r->in_flight_cancel_ = nullptr;
        }
    } unregister{this};

    if (tf_text != current_tf_) {
        // As hso-render bakes it: fitted to the voxels' value range the engine found.
        const hso_engine_info built = session_.info();
        std::vector<std::string> notes;
        const hso_tools::TransferTable table = hso_tools::fit_transfer_function(
            points, built.value_min, built.value_max, "the page's transfer function", &notes);
        const hso_transfer_function_desc tfd = table.desc();
        hso_tools::check(hso_engine_set_transfer_function(session_.get(), &tfd), "transfer function");
        current_tf_ = tf_text;
    }

    hso_render_desc rd{};
    rd.camera = hso_tools::orbit_camera(volume_, f.azimuth, f.elevation, f.distance, 30.0, false, 1.0f, base_);
    hso_tools::pan_camera(&rd.camera, volume_, f.pan_x, f.pan_y);
    // Everything else as hso-render's defaults, so render_command() reproduces the frame.
    rd.step = float(f.step);
    rd.termination_opacity = 0.99f;
    rd.background[3] = 1.0f;
    rd.shading = f.shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    rd.accelerator = HSO_ACCEL_OCTREE;
    rd.leap = HSO_LEAP_EXACT;
    rd.resume = HSO_RESUME_DEFAULT;
    rd.jitter = 1;
    rd.max_samples = kMaxSamples;
    rd.cancel = &cancel;

    std::vector<uint32_t> pixels(size_t(f.width) * f.height);
    hso_image image{};
    image.width = f.width;
    image.height = f.height;
    image.format = HSO_FORMAT_RGBA8;
    image.pixels = pixels.data();
    hso_render_stats stats{};
    const hso_status s = hso_render(session_.get(), &rd, &image, &stats);
    if (s == HSO_ERROR_CANCELLED) {
        std::lock_guard<std::mutex> lock(state_mutex_);
        ++superseded_;
        return false;
    }
    if (s == HSO_ERROR_WORK_LIMIT)
        throw ToolError("the frame needs more than " + std::to_string(kMaxSamples) + " samples (a coarser step)");
    if (s == HSO_ERROR_INVALID_CAMERA && !hso_tools::degenerate_camera_cause(volume_).empty())
        throw ToolError("degenerate camera: " + hso_tools::degenerate_camera_cause(volume_));
    hso_tools::check(s, "render");

    if (f.encoding == FrameEncoding::png) {
        // hso-render's PNG encoding, so the bytes are the same as its -o OUT.png.
        out->bytes = hso_tools::encode_image("frame.png", {f.width, f.height, 4, false}, pixels.data());
        out->mime = "image/png";
    } else {
        // JPEG has no alpha; with the opaque background every pixel's alpha is 1 anyway.
        std::vector<unsigned char> rgb(size_t(f.width) * f.height * 3);
        const unsigned char *rgba = reinterpret_cast<const unsigned char *>(pixels.data());
        for (size_t i = 0; i < size_t(f.width) * f.height; ++i)
            for (int c = 0; c < 3; ++c) rgb[3 * i + size_t(c)] = rgba[4 * i + size_t(c)];
        out->bytes = hso_tools::encode_image("frame.jpg", {f.width, f.height, 3, false}, rgb.data());
        out->mime = "image/jpeg";
    }
    out->render_ms = double(stats.nanoseconds) * 1e-6;
    out->samples = stats.samples;
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++rendered_;
    return true;
}

}  // namespace hso_view
