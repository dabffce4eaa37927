// The one engine behind hso-view, shared by the HTTP server's threads. Frames render one at a
// time (an engine renders one frame at a time), and the newest request wins: a request cancels
// the frame in flight through hso_render_desc.cancel and any older request still waiting, so
// a user dragging the view never waits for frames nobody will see.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/engine_session.h"
#include "common/core/volume.h"
#include "frame_request.h"

namespace hso_view {

struct EncodedFrame {
    std::vector<unsigned char> bytes;
    const char *mime = "image/png";
    double render_ms = 0;  // the engine's own time for the frame (hso_render_stats)
    uint64_t samples = 0;
    // The camera's right, up and back (towards the eye) in the world, unit vectors: the page
    // turns its orientation cube with them.
    double right[3] = {}, up[3] = {}, back[3] = {};
};

class FrameRenderer {
   public:
    // `labels`: the volume is a label map (hso-view --labels), coloured by label tables.
    FrameRenderer(const hso_tools::VolumeFile &volume, uint32_t threads, bool labels);

    // Renders `frame` with `tf_text`, the transfer function in the format of --tf files (or,
    // for a label map, the label table in the format of --labels files), set on the engine only
    // when it differs from the last one, into PNG or JPEG bytes. False when a newer request
    // superseded this one (nothing is written to *out then). Throws UsageError for a bad
    // function or table, ToolError when the engine refuses the frame.
    bool render(const FrameRequest &frame, const std::string &tf_text, EncodedFrame *out);

    // Cancels the frame in flight and every waiting request (for shutting down).
    void cancel_all();

    struct Status {
        bool rendering = false;
        uint64_t rendered = 0, superseded = 0;
    };
    Status status() const;

    const hso_tools::VolumeFile &volume() const { return volume_; }
    hso_engine_info info() const { return session_.info(); }

   private:
    // Under state_mutex_: called by a new request, which takes the next ticket.
    uint64_t take_ticket_and_cancel_older();

    const hso_tools::VolumeFile &volume_;
    hso_tools::EngineSession session_;
    const bool labels_;
    std::mutex engine_mutex_;          // held for the whole of a transfer-function change and render
    std::string current_tf_;           // under engine_mutex_: the text, and the label opacity
    mutable std::mutex state_mutex_;   // guards the fields below
    uint64_t ticket_ = 0;              // the newest request's number
    uint32_t *in_flight_cancel_ = nullptr;
    uint64_t rendered_ = 0, superseded_ = 0;
};

}  // namespace hso_view
