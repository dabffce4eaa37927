#include "frame_renderer.h"

#include <cmath>

#include "common/core/label_table_file.h"
#include "common/core/render_options.h"
#include "common/core/tool_error.h"
#include "common/core/transfer_function_file.h"
#include "common/oiio/image_encode.h"

namespace hso_view {

using hso_tools::ToolError;

namespace {

// hso-render's limit (about five minutes on two cores): a frame asked for with absurd settings
// stops with an error instead of holding the engine.
constexpr uint64_t kMaxSamples = hso_tools::kDefaultMaxSamples;

// The engine's frame (camera.cpp, as pan_camera): right = forward x up, up re-made square.
void camera_axes(const hso_camera &c, EncodedFrame *out) {
    double back[3], up[3], right[3];
    for (int a = 0; a < 3; ++a) back[a] = double(c.position[a]) - double(c.target[a]);
    auto normalise = [](double v[3]) {
        const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (n > 0)
            for (int a = 0; a < 3; ++a) v[a] /= n;
    };
    normalise(back);
    for (int a = 0; a < 3; ++a) up[a] = c.up[a];
    // forward x up with forward = -back
    right[0] = -(back[1] * up[2] - back[2] * up[1]);
    right[1] = -(back[2] * up[0] - back[0] * up[2]);
    right[2] = -(back[0] * up[1] - back[1] * up[0]);
    normalise(right);
    up[0] = back[1] * right[2] - back[2] * right[1];
    up[1] = back[2] * right[0] - back[0] * right[2];
    up[2] = back[0] * right[1] - back[1] * right[0];
    for (int a = 0; a < 3; ++a) out->right[a] = right[a], out->up[a] = up[a], out->back[a] = back[a];
}

}  // namespace

FrameRenderer::FrameRenderer(const hso_tools::VolumeFile &volume, uint32_t threads, bool labels)
    : volume_(volume), session_(volume, threads, 0, false), labels_(labels) {}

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
    hso_tools::LabelTable label_table;
    try {
        if (labels_)
            label_table = hso_tools::parse_label_table(tf_text, "the page's label table", f.scene.label_opacity);
        else
            points = hso_tools::parse_transfer_function(tf_text, "the page's transfer function");
    } catch (const ToolError &e) {
        throw hso_tools::UsageError(e.what());
    }
    const std::string tf_key = labels_ ? tf_text + "\n# label opacity " + std::to_string(f.scene.label_opacity) : tf_text;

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

    if (tf_key != current_tf_) {
        if (labels_) {
            const hso_transfer_function_desc tfd = label_table.desc();
            hso_tools::check(hso_engine_set_transfer_function(session_.get(), &tfd), "label table");
        } else {
            // As hso-render bakes it: fitted to the voxels' value range the engine found.
            const hso_engine_info built = session_.info();
            std::vector<std::string> notes;
            const hso_tools::TransferTable table = hso_tools::fit_transfer_function(
                points, built.value_min, built.value_max, "the page's transfer function", &notes);
            const hso_transfer_function_desc tfd = table.desc();
            hso_tools::check(hso_engine_set_transfer_function(session_.get(), &tfd), "transfer function");
        }
        current_tf_ = tf_key;
    }

    // hso-render's camera and render desc for the same options, so render_command() reproduces
    // the frame; only the cancel flag is the viewer's own.
    const hso_tools::RenderOptions &o = f.scene;
    hso_render_desc rd = hso_tools::render_desc(o, hso_tools::render_camera(o, volume_, o.azimuth));
    rd.mode = o.mode;
    rd.max_samples = kMaxSamples;
    rd.cancel = &cancel;
    camera_axes(rd.camera, out);

    const uint32_t width = o.width, height = o.height;
    std::vector<uint32_t> pixels(size_t(width) * height);
    hso_image image{};
    image.width = width;
    image.height = height;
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
        out->bytes = hso_tools::encode_image("frame.png", {width, height, 4, false}, pixels.data());
        out->mime = "image/png";
    } else {
        // JPEG has no alpha; with the opaque background every pixel's alpha is 1 anyway.
        std::vector<unsigned char> rgb(size_t(width) * height * 3);
        const unsigned char *rgba = reinterpret_cast<const unsigned char *>(pixels.data());
        for (size_t i = 0; i < size_t(width) * height; ++i)
            for (int c = 0; c < 3; ++c) rgb[3 * i + size_t(c)] = rgba[4 * i + size_t(c)];
        out->bytes = hso_tools::encode_image("frame.jpg", {width, height, 3, false}, rgb.data());
        out->mime = "image/jpeg";
    }
    out->render_ms = double(stats.nanoseconds) * 1e-6;
    out->samples = stats.samples;
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++rendered_;
    return true;
}

}  // namespace hso_view
