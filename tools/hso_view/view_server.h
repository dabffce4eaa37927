// hso-view's HTTP side (cpp-httplib): the page, the volume's description, frames, and the
// hso-render command of a frame. Every /api/ request must carry the session token printed in
// the URL (header X-HSO-Token): other web pages the user has open can reach 127.0.0.1 too,
// and must not be able to drive the renderer or read the volume.
#pragma once

#include <string>

#include "frame_renderer.h"
#include "frame_request.h"

namespace hso_view {

struct ServerSettings {
    std::string bind = "127.0.0.1";
    int port = 8080;  // 0 = any free port
    std::string token;
    std::string info_json;  // GET /api/info
    VolumeSource source;    // for the commands
};

class ViewServer {
   public:
    ViewServer(FrameRenderer &renderer, ServerSettings settings);
    ~ViewServer();
    ViewServer(const ViewServer &) = delete;
    ViewServer &operator=(const ViewServer &) = delete;

    // Binds the socket; returns the port (the chosen one for port 0). Throws ToolError naming
    // the address when it cannot (in use, not an address of this machine).
    int bind();
    // Serves until stop(); returns false if the server failed.
    bool run();
    // From any thread: cancels the frame in flight and ends run().
    void stop();

   private:
    struct Impl;
    Impl *impl_;
};

// 128 random bits as 32 hex digits, from the system's random source.
std::string random_token();

}  // namespace hso_view
