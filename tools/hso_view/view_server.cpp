#include "view_server.h"

#include <httplib.h>

#include <cstdio>
#include <random>

#include "common/json_writer.h"
#include "common/tool_error.h"
#include "common/transfer_function_file.h"
#include "page_assets.h"

namespace hso_view {

using hso_tools::ToolError;
using hso_tools::UsageError;

namespace {

// The page's own scripts and styles only: no CDN, no inline script, frames as blob: images.
const char *kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

void reply_text(httplib::Response &res, int status, const std::string &text) {
    res.status = status;
    res.set_content(text + "\n", "text/plain; charset=utf-8");
}

}  // namespace

std::string random_token() {
    std::random_device source;  // /dev/urandom on Linux
    std::string token;
    for (int i = 0; i < 4; ++i) {
        char part[9];
        std::snprintf(part, sizeof part, "%08x", unsigned(source()));
        token += part;
    }
    return token;
}

struct ViewServer::Impl {
    FrameRenderer &renderer;
    ServerSettings settings;
    httplib::Server http;

    Impl(FrameRenderer &r, ServerSettings s) : renderer(r), settings(std::move(s)) {}

    bool authorised(const httplib::Request &req, httplib::Response &res) const {
        if (req.get_header_value("X-HSO-Token") == settings.token) return true;
        reply_text(res, 403, "hso-view: this request lacks the session token (open the URL hso-view printed)");
        return false;
    }

    void routes() {
        // cpp-httplib's default socket option is SO_REUSEPORT, which lets a second hso-view bind
        // the same port and take half the connections; SO_REUSEADDR alone still allows a quick
        // restart on the port while refusing a second listener.
        http.set_socket_options([](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        });
        http.set_payload_max_length(hso_tools::kMaxTransferFunctionBytes);
        http.set_read_timeout(10);
        http.set_write_timeout(30);
        http.set_default_headers({{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}});

        http.Get(R"(/|/[a-z_]+\.(js|css))", [this](const httplib::Request &req, httplib::Response &res) {
            const PageAsset *asset = find_page_asset(req.path);
            if (!asset) return reply_text(res, 404, "hso-view: no such page: " + req.path);
            res.set_header("Content-Security-Policy", kContentSecurityPolicy);
            res.set_content(reinterpret_cast<const char *>(asset->data), asset->size, asset->mime);
        });
        http.Get("/favicon.ico", [](const httplib::Request &, httplib::Response &res) { res.status = 204; });
        http.Get("/api/info", [this](const httplib::Request &req, httplib::Response &res) {
            if (authorised(req, res)) res.set_content(settings.info_json, "application/json");
        });
        http.Get("/api/status", [this](const httplib::Request &req, httplib::Response &res) {
            if (!authorised(req, res)) return;
            const FrameRenderer::Status s = renderer.status();
            hso_tools::JsonWriter j;
            j.begin_object().value("rendering", s.rendering).value("rendered", s.rendered)
                .value("superseded", s.superseded).end_object();
            res.set_content(j.str(), "application/json");
        });
        // The frame's view and settings in the query, its transfer function in the body.
        http.Post("/api/frame", [this](const httplib::Request &req, httplib::Response &res) {
            if (!authorised(req, res)) return;
            // A form body would be parsed into the parameters; the function is plain text.
            if (req.get_header_value("Content-Type").rfind("text/plain", 0) != 0)
                return reply_text(res, 415, "hso-view: the transfer function is sent as text/plain");
            const FrameRequest frame = parse_frame_request(req.params);
            EncodedFrame out;
            if (!renderer.render(frame, req.body, &out)) {
                // Not an error: a newer frame took its place, and that one will be shown.
                res.status = 204;
                res.set_header("X-HSO-Superseded", "1");
                return;
            }
            char ms[32];
            std::snprintf(ms, sizeof ms, "%.3f", out.render_ms);
            res.set_header("X-HSO-Render-Ms", ms);
            res.set_header("X-HSO-Samples", std::to_string(out.samples));
            res.set_content(reinterpret_cast<const char *>(out.bytes.data()), out.bytes.size(), out.mime);
        });
        http.Get("/api/command", [this](const httplib::Request &req, httplib::Response &res) {
            if (!authorised(req, res)) return;
            httplib::Params params = req.params;
            params.erase("format");  // the command writes a PNG whatever the page was sent
            const FrameRequest frame = parse_frame_request(params);
            reply_text(res, 200, render_command(frame, settings.source, "view.tf", "view.png"));
        });
        // A parameter or transfer function the page got wrong is the client's mistake (400);
        // anything else the engine or encoder refused is ours (500). Both say what.
        http.set_exception_handler([](const httplib::Request &, httplib::Response &res, std::exception_ptr ep) {
            try {
                std::rethrow_exception(ep);
            } catch (const UsageError &e) {
                reply_text(res, 400, std::string("hso-view: ") + e.what());
            } catch (const std::exception &e) {
                reply_text(res, 500, std::string("hso-view: ") + e.what());
            } catch (...) {
                reply_text(res, 500, "hso-view: unknown error");
            }
        });
    }
};

ViewServer::ViewServer(FrameRenderer &renderer, ServerSettings settings)
    : impl_(new Impl(renderer, std::move(settings))) {
    impl_->routes();
}

ViewServer::~ViewServer() { delete impl_; }

int ViewServer::bind() {
    const std::string &host = impl_->settings.bind;
    const int port = impl_->settings.port;
    const int bound = port == 0 ? impl_->http.bind_to_any_port(host) : (impl_->http.bind_to_port(host, port) ? port : -1);
    if (bound <= 0)
        throw ToolError("cannot listen on " + host + ":" + std::to_string(port) +
                        (port ? " (in use? --port N picks another, --port 0 any free one)"
                              : " (is it an address of this machine?)"));
    return bound;
}

bool ViewServer::run() { return impl_->http.listen_after_bind(); }

void ViewServer::stop() {
    impl_->renderer.cancel_all();
    impl_->http.stop();
}

}  // namespace hso_view
