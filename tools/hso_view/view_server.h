// hso-view's HTTP side (Boost.Beast on one Asio thread): the page, the volume's description,
// frames, and the hso-render command of a frame. Every /api/ request must carry the session
// token printed in the URL (header X-HSO-Token): other web pages the user has open can reach
// 127.0.0.1 too, and must not be able to drive the renderer or read the volume.
//
// Nothing a client sends costs more than the limits below before it is refused, and no client
// can hold up another: connections are served by one event loop (a slow or idle one holds a
// socket and a small buffer, not a thread), each request has a total deadline for its header
// and body, the header is bounded in bytes and fields, and the token and Host are checked
// before any body byte is read (only an authorised POST /api/frame or /api/slice may have a
// body, of at most 1 MiB in any transfer encoding). Frames render on worker threads (frame_renderer.h), so the
// loop keeps answering while one renders. docs/VIEWER.md, "Limits", lists the numbers.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "frame_renderer.h"
#include "frame_request.h"

namespace hso_view {

struct ServerLimits {
    size_t max_connections = 256;    // open at once; one more is closed at once
    size_t max_header_bytes = 16 << 10;  // request line and header fields
    size_t max_header_fields = 64;
    size_t max_body_bytes = 1 << 20; // a transfer function (kMaxTransferFunctionBytes)
    std::chrono::milliseconds idle_timeout{10000};     // a connection with no request begun
    std::chrono::milliseconds request_deadline{20000}; // first byte to the body's last
    std::chrono::milliseconds write_deadline{30000};   // a response (frames can be 64 MiB)
    unsigned render_threads = 4;     // frames in progress at once (the newest cancels the others)
};

struct ServerSettings {
    std::string bind = "127.0.0.1";
    int port = 8080;  // 0 = any free port
    std::string token;
    std::string info_json;  // GET /api/info
    VolumeSource source;    // for the commands
    VolumeShape shape;      // what frame requests are checked against
    // Host header values accepted besides the loopback names and the bind address (the host
    // name the URL was printed with): any other is a DNS-rebinding page's, and refused.
    std::vector<std::string> extra_hosts;
    ServerLimits limits;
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

    struct Impl;  // defined in view_server.cpp, where the connections use it

   private:
    Impl *impl_;
};

// 128 random bits as 32 hex digits, from the system's random source.
std::string random_token();

}  // namespace hso_view
