#include "view_server.h"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "common/core/json_writer.h"
#include "common/core/tool_error.h"
#include "http_text.h"
#include "page_assets.h"
#include "volume_requests.h"

namespace hso_view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;
using hso_tools::ToolError;
using hso_tools::UsageError;

namespace {

// The page's own scripts and styles only: no CDN, no inline script, frames as blob: images.
const char *kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

Response make_response(http::status status, const std::string &content_type, std::string body) {
    Response res{status, 11};
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    if (!content_type.empty()) res.set(http::field::content_type, content_type);
    res.body() = std::move(body);
    return res;
}

Response text_response(http::status status, const std::string &text) {
    return make_response(status, "text/plain; charset=utf-8", text + "\n");
}

// A parameter or transfer function the page got wrong is the client's mistake (400); anything
// else the engine or encoder refused is ours (500). Both say what.
Response error_response(std::exception_ptr ep) {
    try {
        std::rethrow_exception(ep);
    } catch (const UsageError &e) {
        return text_response(http::status::bad_request, std::string("hso-view: ") + e.what());
    } catch (const std::exception &e) {
        return text_response(http::status::internal_server_error, std::string("hso-view: ") + e.what());
    } catch (...) {
        return text_response(http::status::internal_server_error, "hso-view: unknown error");
    }
}

// Frames render here, off the network thread, first come first served.
class WorkerPool {
   public:
    explicit WorkerPool(unsigned threads) {
        for (unsigned i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
    }
    ~WorkerPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;  // queued jobs are dropped: their connections are closing
        }
        wake_.notify_all();
        for (std::thread &t : threads_) t.join();
    }
    void post(std::function<void()> job) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (stopping_) return;
            jobs_.push_back(std::move(job));
        }
        wake_.notify_one();
    }

   private:
    void work() {
        for (;;) {
            std::function<void()> job;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
                if (stopping_) return;
                job = std::move(jobs_.front());
                jobs_.pop_front();
            }
            job();
        }
    }
    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::function<void()>> jobs_;
    bool stopping_ = false;
    std::vector<std::thread> threads_;
};

bool is_ip_literal(const std::string &host) {
    error_code ec;
    asio::ip::make_address(host, ec);
    return !ec;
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
    const ServerSettings settings;
    const ServerLimits &limits = settings.limits;
    std::set<std::string> hosts;   // Host names accepted (host_of form)
    bool any_ip_host = false;      // bound to every address: any IP literal names this machine
    size_t connections = 0;        // open sessions; the network thread's only
    // Declared after what sessions use: the io_context's destructor destroys the sessions its
    // handlers still hold, and the workers are joined before it (their jobs hold sessions too).
    asio::io_context ioc{1};
    tcp::acceptor acceptor{ioc};
    asio::steady_timer accept_retry{ioc};
    asio::steady_timer stop_grace{ioc};
    WorkerPool workers;

    Impl(FrameRenderer &r, ServerSettings s)
        : renderer(r), settings(std::move(s)), workers(settings.limits.render_threads) {
        hosts = {"localhost", "127.0.0.1", "::1", host_of(settings.bind)};
        for (const std::string &h : settings.extra_hosts) hosts.insert(host_of(h));
        any_ip_host = settings.bind == "0.0.0.0" || settings.bind == "::";
    }

    bool host_allowed(const std::string &host) const {
        return hosts.count(host) || (any_ip_host && is_ip_literal(host));
    }

    void accept();
};

namespace {

// One connection: read a request within the limits, answer it, and again while it keeps alive.
class Session : public std::enable_shared_from_this<Session> {
   public:
    Session(ViewServer::Impl &server, tcp::socket socket)
        : server_(server), limits_(server.limits), stream_(std::move(socket)),
          buffer_(server.limits.max_header_bytes + 4096) {
        ++server_.connections;
    }
    ~Session() { --server_.connections; }

    void start() { wait_for_request(); }

   private:
    // Idle until the first byte of a request; from then on the request's deadline runs.
    void wait_for_request() {
        if (buffer_.size() > 0) return read_header();  // a pipelined request is already here
        stream_.expires_after(limits_.idle_timeout);
        stream_.async_read_some(buffer_.prepare(4096), [self = shared_from_this()](error_code ec, size_t n) {
            if (ec) return self->close();
            self->buffer_.commit(n);
            self->read_header();
        });
    }

    void read_header() {
        stream_.expires_after(limits_.request_deadline);
        parser_.emplace();
        parser_->header_limit(uint32_t(limits_.max_header_bytes));
        // Set once the header passed (on_header): a Content-Length over it would fail the
        // header itself, before the token could be refused. (Not boost::none: Boost 1.74
        // compares a length with an empty optional as greater, and fails every body.)
        parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
        http::async_read_header(stream_, buffer_, *parser_, [self = shared_from_this()](error_code ec, size_t) {
            self->on_header(ec);
        });
    }

    void on_header(error_code ec) {
        if (ec == http::error::header_limit || ec == http::error::buffer_overflow)
            return refuse(http::status::request_header_fields_too_large,
                          "the request header is over the " + std::to_string(limits_.max_header_bytes) + " byte limit");
        if (ec == beast::error::timeout || ec == http::error::end_of_stream || ec == asio::error::eof ||
            ec == asio::error::connection_reset || ec == asio::error::operation_aborted)
            return close();
        if (ec) return refuse(http::status::bad_request, "malformed request (" + ec.message() + ")");

        const auto &req = parser_->get();
        if (size_t(std::distance(req.begin(), req.end())) > limits_.max_header_fields)
            return refuse(http::status::request_header_fields_too_large,
                          "more than " + std::to_string(limits_.max_header_fields) + " header fields");
        const auto host_field = req.find(http::field::host);
        if (host_field == req.end()) return refuse(http::status::bad_request, "the request has no Host header");
        const std::string host = host_of(std::string(host_field->value()));
        if (!server_.host_allowed(host))
            return refuse(http::status::forbidden,
                          "Host '" + std::string(host_field->value()) +
                              "' is neither this machine's loopback nor the address hso-view listens on "
                              "(a page from another site, through DNS rebinding?)");

        const std::string target(req.target());
        const size_t q = target.find('?');
        path_ = percent_decode(std::string_view(target).substr(0, q), false);
        query_ = q == std::string::npos ? std::string() : target.substr(q + 1);
        // The token before any body byte is read.
        if (path_.rfind("/api/", 0) == 0 && req["X-HSO-Token"] != server_.settings.token)
            return refuse(http::status::forbidden,
                          "this request lacks the session token (open the URL hso-view printed)");

        const bool has_body = parser_->chunked() || (parser_->content_length() && *parser_->content_length() > 0);
        const bool takes_body = (path_ == "/api/frame" || path_ == "/api/slice") && req.method() == http::verb::post;
        if (takes_body && has_body && req[http::field::content_type].substr(0, 10) != "text/plain")
            // A form body would be parsed into the parameters; the function is plain text.
            return refuse(http::status::unsupported_media_type,
                          "the transfer function or label table is sent as text/plain");
        if (has_body && !takes_body) return refuse(http::status::payload_too_large, "this request takes no body");
        if (parser_->content_length() && *parser_->content_length() > limits_.max_body_bytes) return refuse_body_size();
        parser_->body_limit(limits_.max_body_bytes);  // the decoded body, chunk by chunk
        if (!has_body || parser_->is_done()) return answer();
        if (beast::iequals(req[http::field::expect], "100-continue")) {
            auto go_on = std::make_shared<http::response<http::empty_body>>(http::status::continue_, 11);
            return http::async_write(stream_, *go_on, [self = shared_from_this(), go_on](error_code e, size_t) {
                if (e) return self->close();
                self->read_body();
            });
        }
        read_body();
    }

    void read_body() {
        http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](error_code ec, size_t) {
            if (ec == http::error::body_limit) return self->refuse_body_size();
            if (ec == beast::error::timeout || ec == asio::error::eof || ec == http::error::end_of_stream ||
                ec == asio::error::connection_reset || ec == asio::error::operation_aborted)
                return self->close();
            if (ec) return self->refuse(http::status::bad_request, "malformed request body (" + ec.message() + ")");
            self->answer();
        });
    }

    void refuse_body_size() {
        refuse(http::status::payload_too_large,
               "the body is over the " + std::to_string(limits_.max_body_bytes) + " byte limit");
    }

    // Answers and closes: what is left of the request is not read.
    void refuse(http::status status, const std::string &why) {
        Response res = text_response(status, "hso-view: " + why);
        res.keep_alive(false);
        lingering_ = true;
        send(std::move(res));
    }

    // After a refusal, a client may still be sending the body it began with (an ordinary
    // client sends it whole before reading): closing with its bytes unread would reset the
    // connection, and the client would see a broken pipe instead of the answer. So, as web
    // servers do, the rest is read and dropped for a while (kLingerBytes, kLingerTime at
    // most, into the bounded buffer), never kept.
    void linger(uint64_t dropped = 0) {
        buffer_.consume(buffer_.size());
        if (dropped >= kLingerBytes) return close();
        stream_.async_read_some(buffer_.prepare(8192), [self = shared_from_this(), dropped](error_code ec, size_t n) {
            if (ec) return self->close();
            self->linger(dropped + n);
        });
    }

    void answer() {
        Request req = parser_->release();
        parser_.reset();
        const bool keep_alive = req.keep_alive();
        if ((path_ == "/api/frame" || path_ == "/api/slice") && req.method() == http::verb::post) {
            // Off this thread: a frame takes from milliseconds to minutes.
            stream_.expires_never();  // the client, who has the token, waits for the frame
            auto params = parse_query(query_);
            const bool frame = path_ == "/api/frame";
            server_.workers.post([self = shared_from_this(), params = std::move(params), body = std::move(req.body()),
                                  keep_alive, frame]() mutable {
                Response res = frame ? self->render_frame(params, body) : self->render_slice(params, body);
                res.keep_alive(keep_alive);
                // The session moves back to its thread whole: no reference is left here, so the
                // session never ends (and touches the server's count) on a worker.
                const auto executor = self->stream_.get_executor();
                asio::post(executor, [self = std::move(self), res = std::move(res)]() mutable { self->send(std::move(res)); });
            });
            return;
        }
        Response res = route(req);
        res.keep_alive(keep_alive);
        send(std::move(res));
    }

    Response route(const Request &req) {
        const bool get = req.method() == http::verb::get;
        try {
            if (path_ == "/api/info" || path_ == "/api/status" || path_ == "/api/command" || path_ == "/api/voxel" ||
                path_ == "/api/frame" || path_ == "/api/slice") {
                if (!get) return text_response(http::status::method_not_allowed, "hso-view: " + path_ + " takes GET");
                if (path_ == "/api/info")
                    return make_response(http::status::ok, "application/json", server_.settings.info_json);
                if (path_ == "/api/status") {
                    const FrameRenderer::Status s = server_.renderer.status();
                    hso_tools::JsonWriter j;
                    j.begin_object().value("rendering", s.rendering).value("rendered", s.rendered)
                        .value("superseded", s.superseded).end_object();
                    return make_response(http::status::ok, "application/json", j.str());
                }
                if (path_ == "/api/command") {
                    auto params = parse_query(query_);
                    params.erase("format");  // the command writes a PNG whatever the page was sent
                    const FrameRequest frame = parse_frame_request(params, server_.settings.shape);
                    const std::string table = server_.settings.source.labels ? "view-labels.txt" : "view.tf";
                    return text_response(http::status::ok, render_command(frame, server_.settings.source, table, "view.png"));
                }
                if (path_ == "/api/voxel")
                    return make_response(http::status::ok, "application/json",
                                         voxel_json(server_.renderer.volume(), parse_query(query_)));
                return text_response(http::status::method_not_allowed, "hso-view: " + path_ + " takes POST");
            }
            if (path_ == "/favicon.ico" && get) return make_response(http::status::no_content, "", "");
            const PageAsset *asset = get ? find_page_asset(path_) : nullptr;
            if (!asset) return text_response(http::status::not_found, "hso-view: no such page: " + path_);
            Response res = make_response(http::status::ok, asset->mime,
                                         std::string(reinterpret_cast<const char *>(asset->data), asset->size));
            res.set("Content-Security-Policy", kContentSecurityPolicy);
            return res;
        } catch (...) {
            return error_response(std::current_exception());
        }
    }

    // On a worker thread: one slice pane's image (reads the volume only).
    Response render_slice(const std::multimap<std::string, std::string> &params, const std::string &table_text) {
        try {
            const std::vector<unsigned char> png =
                slice_png(server_.renderer.volume(), server_.settings.shape.labels, params, table_text);
            return make_response(http::status::ok, "image/png", std::string(png.begin(), png.end()));
        } catch (...) {
            return error_response(std::current_exception());
        }
    }

    // On a worker thread: touches no socket, only the renderer.
    Response render_frame(const std::multimap<std::string, std::string> &params, const std::string &tf_text) {
        try {
            const FrameRequest frame = parse_frame_request(params, server_.settings.shape);
            EncodedFrame out;
            if (!server_.renderer.render(frame, tf_text, &out)) {
                // Not an error: a newer frame took its place, and that one will be shown.
                Response res = make_response(http::status::no_content, "", "");
                res.set("X-HSO-Superseded", "1");
                return res;
            }
            char ms[32];
            std::snprintf(ms, sizeof ms, "%.3f", out.render_ms);
            Response res = make_response(http::status::ok, out.mime, std::string(out.bytes.begin(), out.bytes.end()));
            res.set("X-HSO-Render-Ms", ms);
            res.set("X-HSO-Samples", std::to_string(out.samples));
            std::string axes;  // right, up, back: what the page's orientation cube turns with
            for (const double *v : {out.right, out.up, out.back})
                for (int a = 0; a < 3; ++a) {
                    char number[32];
                    std::snprintf(number, sizeof number, "%.6f", v[a]);
                    axes += (axes.empty() ? "" : ",") + std::string(number);
                }
            res.set("X-HSO-Camera", axes);
            return res;
        } catch (...) {
            return error_response(std::current_exception());
        }
    }

    void send(Response res) {
        response_ = std::make_shared<Response>(std::move(res));
        response_->prepare_payload();
        stream_.expires_after(limits_.write_deadline);
        http::async_write(stream_, *response_, [self = shared_from_this()](error_code ec, size_t) {
            const bool again = !ec && self->response_->keep_alive();
            self->response_.reset();
            if (again) return self->wait_for_request();
            if (ec || !self->lingering_) return self->close();
            error_code ignored;
            self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);  // the answer is complete
            self->stream_.expires_after(kLingerTime);
            self->linger();
        });
    }

    void close() {
        error_code ignored;
        stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        stream_.close();
    }

    ViewServer::Impl &server_;
    const ServerLimits &limits_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;  // bounded: a header that does not fit is refused
    std::optional<http::request_parser<http::string_body>> parser_;
    std::string path_, query_;
    std::shared_ptr<Response> response_;
    bool lingering_ = false;  // a refusal: the rest of the request is dropped, then the connection closed
    static constexpr uint64_t kLingerBytes = 4 << 20;
    static constexpr std::chrono::seconds kLingerTime{2};
};

}  // namespace

void ViewServer::Impl::accept() {
    acceptor.async_accept([this](error_code ec, tcp::socket socket) {
        if (ec == asio::error::operation_aborted) return;  // closed: stopping
        if (ec) {
            // Out of descriptors, say: try again shortly rather than spin.
            accept_retry.expires_after(std::chrono::milliseconds(100));
            accept_retry.async_wait([this](error_code e) {
                if (!e) accept();
            });
            return;
        }
        if (connections >= limits.max_connections) {
            error_code ignored;
            socket.close(ignored);  // over the cap: the connections already open keep their turn
        } else {
            error_code ignored;
            socket.set_option(tcp::no_delay(true), ignored);
            std::make_shared<Session>(*this, std::move(socket))->start();
        }
        accept();
    });
}

ViewServer::ViewServer(FrameRenderer &renderer, ServerSettings settings)
    : impl_(new Impl(renderer, std::move(settings))) {}

ViewServer::~ViewServer() { delete impl_; }

int ViewServer::bind() {
    const std::string &host = impl_->settings.bind;
    const int port = impl_->settings.port;
    auto fail = [&] {
        return ToolError("cannot listen on " + host + ":" + std::to_string(port) +
                         (port ? " (in use? --port N picks another, --port 0 any free one)"
                               : " (is it an address of this machine?)"));
    };
    error_code ec;
    tcp::resolver resolver(impl_->ioc);
    const auto found = resolver.resolve(host, std::to_string(port),
                                        tcp::resolver::passive | tcp::resolver::numeric_service, ec);
    if (ec || found.empty()) throw fail();
    const tcp::endpoint at = *found.begin();
    tcp::acceptor &a = impl_->acceptor;
    // SO_REUSEADDR alone allows a quick restart on the port while refusing a second listener
    // (SO_REUSEPORT would let a second hso-view take half the connections).
    if (a.open(at.protocol(), ec) || a.set_option(tcp::acceptor::reuse_address(true), ec) || a.bind(at, ec) ||
        a.listen(asio::socket_base::max_listen_connections, ec))
        throw fail();
    return a.local_endpoint().port();
}

bool ViewServer::run() {
    impl_->accept();
    try {
        impl_->ioc.run();
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hso-view: the HTTP server failed: %s\n", e.what());
        return false;
    }
    return true;
}

void ViewServer::stop() {
    impl_->renderer.cancel_all();
    // No new connections; the frames just cancelled get their answers (204) for half a second,
    // then the loop ends, and the connections still open close as the server is destroyed.
    asio::post(impl_->ioc, [impl = impl_] {
        error_code ignored;
        impl->acceptor.close(ignored);
        impl->stop_grace.expires_after(std::chrono::milliseconds(500));
        impl->stop_grace.async_wait([impl](error_code) { impl->ioc.stop(); });
    });
}

}  // namespace hso_view
