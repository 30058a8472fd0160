// The one translation unit with Boost.Beast and Asio (their compile time is large).
// Boost 1.74's asio/awaitable.hpp uses std::exchange without including <utility>, which GCC 12
// in C++20 mode does not bring in on its own: <utility> must come before any Boost header.
#include <utility>

#include "app/web_server.hpp"

#include "app/client_flow.hpp"
#include "app/errors.hpp"
#include "app/serve_security.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <fcntl.h>

#include <atomic>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <variant>

namespace hmps::serve {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr std::uint32_t http_header_limit = 8 * 1024;
constexpr std::uint64_t http_body_limit = 8 * 1024;
constexpr auto http_timeout = std::chrono::seconds(30);

constexpr std::string_view content_security_policy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; "
    "connect-src 'self'; frame-ancestors 'none'";

// Boost 1.74 opens sockets without SOCK_CLOEXEC: a child process (ffmpeg) would inherit them
// and keep a client's connection, or the listening port, open after the server closed it.
void mark_close_on_exec(int descriptor) {
    const int flags = ::fcntl(descriptor, F_GETFD);
    if (flags >= 0) ::fcntl(descriptor, F_SETFD, flags | FD_CLOEXEC);
}

// Beast 1.74 speaks boost::string_view.
std::string_view standard(beast::string_view text) {
    return {text.data(), text.size()};
}
beast::string_view beast_view(std::string_view text) {
    return {text.data(), text.size()};
}

template <typename Fields> void add_security_headers(Fields& fields) {
    fields.set(http::field::server, "hmps");
    fields.set("Content-Security-Policy", beast_view(content_security_policy));
    fields.set("X-Content-Type-Options", "nosniff");
    fields.set(http::field::cache_control, "no-store");
    fields.set("Referrer-Policy", "no-referrer");
}

template <typename Request> std::string header_text(const Request& request, http::field name) {
    const auto found = request.find(name);
    return found == request.end() ? std::string() : std::string(found->value());
}

bool offers_subprotocol(std::string_view offered, std::string_view wanted) {
    while (!offered.empty()) {
        const auto comma = offered.find(',');
        std::string_view item = offered.substr(0, comma);
        while (!item.empty() && item.front() == ' ')
            item.remove_prefix(1);
        while (!item.empty() && item.back() == ' ')
            item.remove_suffix(1);
        if (item == wanted) return true;
        if (comma == std::string_view::npos) break;
        offered.remove_prefix(comma + 1);
    }
    return false;
}

using StringResponse = http::response<http::string_body>;
using FileResponse = http::response<http::file_body>;
using Answer = std::variant<StringResponse, FileResponse>;

std::string quoted_file_name(const std::string& name) {
    std::string out = name;
    for (char& c : out)
        if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) c = '_';
    return out;
}

} // namespace

struct WebServer::Impl {
    struct WebSocketSession;
    struct HttpSession;

    WebServerConfig config;
    WebServerHandler handler;
    asio::io_context context{1};
    tcp::acceptor acceptor{context};
    std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
    std::thread thread;
    int bound_port = 0;

    std::atomic<int> connected{0}; // WebSocket clients past the handshake
    std::atomic<int> ready{0};     // of those, the ones that could take a new frame
    std::atomic<int> controller_id{0};

    // Network thread only:
    std::map<int, std::shared_ptr<WebSocketSession>> sockets; // by id: connection order
    std::set<std::shared_ptr<HttpSession>> http_sessions;
    std::vector<Download> downloads;
    std::shared_ptr<const std::string> latest_frame;
    std::uint32_t latest_number = 0;
    int next_client = 1;
    bool stopping = false;

    Impl(WebServerConfig configuration, WebServerHandler callbacks)
        : config(std::move(configuration)), handler(std::move(callbacks)) {}

    void listen();
    void accept();
    void on_accept(beast::error_code error, tcp::socket socket);

    template <typename Request> bool authorized(const Request& request) const;
    Answer answer(const http::request<http::string_body>& request);
    StringResponse text_response(const http::request<http::string_body>& request,
                                 http::status status, std::string body,
                                 std::string_view content_type = "text/plain; charset=utf-8") const;
    void upgrade(std::shared_ptr<HttpSession> session, http::request<http::string_body>&& request);

    void client_accepted(const std::shared_ptr<WebSocketSession>& session);
    void client_gone(int id);
    void make_controller(int id);
    void update_ready();
    void close_everything();
};

// ---------------------------------------------------------------------------------------------
// One WebSocket client.
struct WebServer::Impl::WebSocketSession : std::enable_shared_from_this<WebSocketSession> {
    Impl& server;
    int id;
    websocket::stream<beast::tcp_stream> socket;
    http::request<http::string_body> upgrade_request;
    beast::flat_buffer buffer;
    ClientFlow flow;
    RateLimiter limiter;
    int bad_messages = 0;
    bool accepted = false;
    bool closing = false;

    WebSocketSession(Impl& owner, int client, beast::tcp_stream&& stream,
                     http::request<http::string_body>&& request)
        : server(owner), id(client), socket(std::move(stream)), upgrade_request(std::move(request)),
          limiter(owner.config.max_messages_per_second) {}

    void start() {
        beast::get_lowest_layer(socket).expires_never(); // the WebSocket's own timeouts apply
        socket.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
        socket.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
            add_security_headers(response);
            response.set(http::field::sec_websocket_protocol, beast_view(websocket_subprotocol));
        }));
        socket.read_message_max(max_client_message_bytes);
        socket.auto_fragment(false);
        socket.async_accept(upgrade_request, [self = shared_from_this()](beast::error_code error) {
            self->on_handshake(error);
        });
    }

    void on_handshake(beast::error_code error) {
        if (closing) return;
        if (error) {
            closing = true;
            server.client_gone(id);
            return;
        }
        accepted = true;
        server.client_accepted(shared_from_this());
        read();
    }

    void read() {
        socket.async_read(buffer,
                          [self = shared_from_this()](beast::error_code error, std::size_t) {
                              self->on_read(error);
                          });
    }

    void on_read(beast::error_code error) {
        if (closing) return;
        if (error) { // closed by the client, timed out, or a message over read_message_max
            closing = true;
            beast::error_code ignored;
            beast::get_lowest_layer(socket).socket().close(ignored);
            server.client_gone(id);
            return;
        }
        const std::string text = beast::buffers_to_string(buffer.data());
        buffer.consume(buffer.size());
        if (!limiter.allow()) {
            close(websocket::close_code::policy_error,
                  "more than " +
                      std::to_string(static_cast<int>(server.config.max_messages_per_second)) +
                      " messages a second");
            return;
        }
        if (!socket.got_text()) {
            refuse("binary messages are not accepted (send JSON text)");
        } else {
            try {
                handle(parse_client_message(text, server.config.frame_width,
                                            server.config.frame_height));
            } catch (const ProtocolError& bad) {
                refuse(bad.what());
            }
        }
        if (!closing) read();
    }

    void refuse(const std::string& why) {
        send_text(error_message(why), false);
        if (++bad_messages >= server.config.max_bad_messages)
            close(websocket::close_code::policy_error, "too many bad messages");
    }

    void handle(ClientMessage message) {
        const bool controller = server.controller_id.load() == id;
        if (const auto* ack = std::get_if<Ack>(&message)) {
            flow.acknowledge(ack->frame);
            pump();
            const bool room = flow.can_take_frame();
            server.update_ready();
            if (room && server.handler.ready) server.handler.ready();
        } else if (const auto* view = std::get_if<ViewPreferences>(&message)) {
            flow.set_in_flight_limit(view->in_flight);
            pump();
            const bool room = flow.can_take_frame();
            server.update_ready();
            if (room && server.handler.ready) server.handler.ready();
        } else if (const auto* command = std::get_if<Command>(&message);
                   command && command->name == "take_control") {
            if (!controller) server.make_controller(id);
        } else if (!controller) {
            send_text(error_message("viewer: only the controller sends input, commands and "
                                    "settings (take_control first)"),
                      false);
            return;
        }
        if (server.handler.message) server.handler.message(id, std::move(message));
    }

    void send_text(std::string text, bool is_status) {
        if (closing) return;
        if (!flow.offer_text(std::move(text), is_status)) {
            close(websocket::close_code::policy_error, "the client reads nothing");
            return;
        }
        pump();
    }

    void offer_frame(const std::shared_ptr<const std::string>& frame, std::uint32_t number) {
        if (closing) return;
        flow.offer_frame(frame, number);
        pump();
    }

    // Starts the next write when none is running (one write at a time per client).
    void pump() {
        if (!accepted || closing) return;
        ClientFlow::Outgoing out = flow.next();
        if (!out.data) return;
        socket.binary(out.binary);
        const auto& bytes = *out.data;
        socket.async_write(asio::buffer(bytes.data(), bytes.size()),
                           [self = shared_from_this(),
                            data = std::move(out.data)](beast::error_code error, std::size_t) {
                               self->flow.write_done();
                               if (self->closing) return;
                               if (error) {
                                   self->closing = true;
                                   beast::error_code ignored;
                                   beast::get_lowest_layer(self->socket).socket().close(ignored);
                                   self->server.client_gone(self->id);
                                   return;
                               }
                               self->pump();
                               self->server.update_ready();
                           });
    }

    // A close frame with the reason, then the connection goes; the client is gone at once.
    void close(websocket::close_code code, const std::string& reason) {
        if (closing) return;
        closing = true;
        server.client_gone(id);
        socket.async_close(websocket::close_reason(code, reason),
                           [self = shared_from_this()](beast::error_code) {
                               beast::error_code ignored;
                               beast::get_lowest_layer(self->socket).socket().close(ignored);
                           });
    }

    void drop() {
        closing = true;
        beast::error_code ignored;
        beast::get_lowest_layer(socket).socket().close(ignored);
    }
};

// ---------------------------------------------------------------------------------------------
// One HTTP connection: requests one after the other until it closes or becomes a WebSocket.
struct WebServer::Impl::HttpSession : std::enable_shared_from_this<HttpSession> {
    Impl& server;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    std::optional<http::request_parser<http::string_body>> parser;

    HttpSession(Impl& owner, tcp::socket&& socket) : server(owner), stream(std::move(socket)) {}

    void read() {
        parser.emplace();
        parser->header_limit(http_header_limit);
        parser->body_limit(http_body_limit);
        stream.expires_after(http_timeout);
        http::async_read(stream, buffer, *parser,
                         [self = shared_from_this()](beast::error_code error, std::size_t) {
                             self->on_read(error);
                         });
    }

    void on_read(beast::error_code error) {
        if (server.stopping) return;
        if (error == http::error::header_limit || error == http::error::body_limit ||
            error == http::error::buffer_overflow) {
            const bool header = error != http::error::body_limit;
            http::request<http::string_body> none;
            auto response = server.text_response(
                none,
                header ? http::status::request_header_fields_too_large
                       : http::status::payload_too_large,
                header ? "request header over 8 KiB\n" : "request body over 8 KiB\n");
            response.keep_alive(false);
            write(std::move(response));
            return;
        }
        if (error) {
            finish();
            return;
        }
        http::request<http::string_body> request = parser->release();
        if (websocket::is_upgrade(request)) {
            server.upgrade(shared_from_this(), std::move(request));
            return;
        }
        write(server.answer(request));
    }

    void write(Answer&& answer) {
        std::visit(
            [&](auto& response) {
                // The response lives until its write completes.
                auto kept = std::make_shared<std::decay_t<decltype(response)>>(std::move(response));
                http::async_write(
                    stream, *kept,
                    [self = shared_from_this(), kept](beast::error_code error, std::size_t) {
                        if (error || !kept->keep_alive() || self->server.stopping) {
                            self->finish();
                            return;
                        }
                        self->read();
                    });
            },
            answer);
    }

    void finish() {
        beast::error_code ignored;
        stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
        stream.close();
        server.http_sessions.erase(shared_from_this());
    }
};

// ---------------------------------------------------------------------------------------------

void WebServer::Impl::listen() {
    const std::string port_flag = "--port " + std::to_string(config.port);
    if (config.port < 0 || config.port > 65535)
        throw InputError(port_flag + ": a port is 0..65535 (0: any free port)");
    const std::string address_text = config.bind == "localhost" ? "127.0.0.1" : config.bind;
    beast::error_code error;
    const asio::ip::address address = asio::ip::make_address(address_text, error);
    if (error)
        throw InputError("--bind " + config.bind +
                         ": not an IP address (e.g. 127.0.0.1, ::1 or 0.0.0.0)");
    const tcp::endpoint endpoint(address, static_cast<unsigned short>(config.port));
    acceptor.open(endpoint.protocol(), error);
    if (error) throw InputError("--bind " + config.bind + ": " + error.message());
    mark_close_on_exec(acceptor.native_handle());
    acceptor.set_option(asio::socket_base::reuse_address(true), error);
    acceptor.bind(endpoint, error);
    if (error == asio::error::address_in_use)
        throw InputError(port_flag + ": address already in use (another server? choose another "
                                     "port, or --port 0 for any free one)");
    if (error == boost::system::errc::address_not_available)
        throw InputError("--bind " + config.bind + ": not an address of this machine");
    if (error == asio::error::access_denied)
        throw InputError(port_flag + ": permission denied (ports below 1024 need privileges)");
    if (error) throw InputError(port_flag + ": cannot bind: " + error.message());
    acceptor.listen(asio::socket_base::max_listen_connections, error);
    if (error) throw InputError(port_flag + ": cannot listen: " + error.message());
    bound_port = acceptor.local_endpoint().port();
}

void WebServer::Impl::accept() {
    acceptor.async_accept(context, [this](beast::error_code error, tcp::socket socket) {
        on_accept(error, std::move(socket));
    });
}

void WebServer::Impl::on_accept(beast::error_code error, tcp::socket socket) {
    if (stopping || !acceptor.is_open()) return;
    if (!error) {
        mark_close_on_exec(socket.native_handle());
        beast::error_code ignored;
        socket.set_option(tcp::no_delay(true), ignored); // small messages (acks, status) at once
        auto session = std::make_shared<HttpSession>(*this, std::move(socket));
        http_sessions.insert(session);
        session->read();
    }
    accept();
}

template <typename Request> bool WebServer::Impl::authorized(const Request& request) const {
    if (config.token.empty()) return false;
    const auto [first, last] = request.equal_range(http::field::cookie);
    for (auto cookie = first; cookie != last; ++cookie) {
        const auto value = cookie_value(standard(cookie->value()), token_cookie_name);
        if (value && same_secret(*value, config.token)) return true;
    }
    const auto query = query_value(standard(request.target()), "token");
    return query && same_secret(*query, config.token);
}

StringResponse WebServer::Impl::text_response(const http::request<http::string_body>& request,
                                              http::status status, std::string body,
                                              std::string_view content_type) const {
    StringResponse response{status, request.version() ? request.version() : 11};
    add_security_headers(response);
    response.set(http::field::content_type, beast_view(content_type));
    response.keep_alive(request.keep_alive());
    response.body() = std::move(body);
    response.prepare_payload();
    return response;
}

Answer WebServer::Impl::answer(const http::request<http::string_body>& request) {
    const auto refuse = [&](http::status status, std::string why) -> Answer {
        return text_response(request, status, std::move(why) + "\n");
    };
    const std::string host = header_text(request, http::field::host);
    if (!host_allowed(host, config.bind, bound_port))
        return refuse(http::status::forbidden, "Host not allowed");
    const auto origin = request.find(http::field::origin);
    if (origin != request.end() && !origin_allowed(standard(origin->value()), host))
        return refuse(http::status::forbidden, "Origin not allowed");
    if (request.method() != http::verb::get) {
        auto response =
            text_response(request, http::status::method_not_allowed, "only GET is served\n");
        response.set(http::field::allow, "GET");
        return response;
    }
    const std::string_view target = standard(request.target());
    const std::string_view path = target_path(target);
    if (path == "/") {
        if (const auto token = query_value(target, "token")) {
            if (!same_secret(*token, config.token))
                return refuse(http::status::forbidden, "wrong token");
            // The token leaves the address bar and the history: from now on the cookie carries it.
            auto response = text_response(request, http::status::see_other, "");
            response.set(http::field::location, "/");
            response.set(http::field::set_cookie, std::string(token_cookie_name) + "=" +
                                                      config.token +
                                                      "; HttpOnly; SameSite=Strict; Path=/");
            return response;
        }
        return text_response(request, http::status::ok, std::string(config.assets.page),
                             "text/html; charset=utf-8");
    }
    if (path == "/app.js")
        return text_response(request, http::status::ok, std::string(config.assets.script),
                             "text/javascript; charset=utf-8");
    if (path == "/app.css")
        return text_response(request, http::status::ok, std::string(config.assets.style),
                             "text/css; charset=utf-8");
    if (path == "/ws")
        return refuse(http::status::upgrade_required, "a WebSocket upgrade is expected");
    static constexpr std::string_view download_prefix = "/download/";
    if (path.substr(0, download_prefix.size()) == download_prefix) {
        if (!authorized(request)) return refuse(http::status::forbidden, "token required");
        // By name from the server's own list, compared as sent: no decoding, no path from the
        // client ever reaches the file system.
        const std::string_view name = path.substr(download_prefix.size());
        const auto found = std::find_if(downloads.begin(), downloads.end(),
                                        [&](const Download& file) { return file.name == name; });
        if (found == downloads.end()) return refuse(http::status::not_found, "no such download");
        const int descriptor = ::open(found->path.c_str(), O_RDONLY | O_CLOEXEC);
        if (descriptor < 0) return refuse(http::status::not_found, "the file is gone");
        beast::file_posix file;
        file.native_handle(descriptor);
        FileResponse response{http::status::ok, request.version()};
        beast::error_code error;
        response.body().reset(std::move(file), error);
        if (error) return refuse(http::status::not_found, "the file cannot be read");
        add_security_headers(response);
        response.set(http::field::content_type, beast_view(content_type_for(found->name)));
        response.set(http::field::content_disposition,
                     "attachment; filename=\"" + quoted_file_name(found->name) + "\"");
        response.keep_alive(request.keep_alive());
        response.prepare_payload();
        return response;
    }
    return refuse(http::status::not_found, "not found");
}

void WebServer::Impl::upgrade(std::shared_ptr<HttpSession> session,
                              http::request<http::string_body>&& request) {
    const auto refuse = [&](http::status status, std::string why) {
        auto response = text_response(request, status, std::move(why) + "\n");
        response.keep_alive(false);
        session->write(std::move(response));
    };
    const std::string host = header_text(request, http::field::host);
    if (!host_allowed(host, config.bind, bound_port))
        return refuse(http::status::forbidden, "Host not allowed");
    // Browsers apply no same-origin policy to WebSockets: without this check any web page the
    // user visits could drive the simulation (cross-site WebSocket hijacking).
    if (!origin_allowed(header_text(request, http::field::origin), host))
        return refuse(http::status::forbidden, "Origin missing or not allowed");
    if (target_path(standard(request.target())) != "/ws")
        return refuse(http::status::not_found, "not found");
    if (!authorized(request)) return refuse(http::status::forbidden, "token required");
    if (!offers_subprotocol(header_text(request, http::field::sec_websocket_protocol),
                            websocket_subprotocol))
        return refuse(http::status::bad_request, "the WebSocket subprotocol " +
                                                     std::string(websocket_subprotocol) +
                                                     " is required");
    if (static_cast<int>(sockets.size()) >= config.max_clients)
        return refuse(http::status::service_unavailable,
                      "at most " + std::to_string(config.max_clients) + " clients");
    http_sessions.erase(session);
    const int id = next_client++;
    auto client = std::make_shared<WebSocketSession>(*this, id, std::move(session->stream),
                                                     std::move(request));
    sockets.emplace(id, client);
    client->start();
}

void WebServer::Impl::client_accepted(const std::shared_ptr<WebSocketSession>& session) {
    ++connected;
    const bool controller = controller_id.load() == 0;
    if (controller) controller_id = session->id;
    if (handler.hello) session->send_text(handler.hello(session->id, controller), false);
    // A new client sees the current picture at once, without waiting for a change.
    if (latest_frame) session->offer_frame(latest_frame, latest_number);
    update_ready();
    if (session->flow.can_take_frame() && handler.ready) handler.ready();
}

void WebServer::Impl::client_gone(int id) {
    const auto found = sockets.find(id);
    if (found == sockets.end()) return;
    const bool was_accepted = found->second->accepted;
    sockets.erase(found);
    if (!was_accepted) return;
    --connected;
    update_ready();
    if (stopping) return;
    if (handler.closed) handler.closed(id);
    if (controller_id.load() == id) {
        controller_id = 0;
        // The earliest connected client left becomes the controller, told by a new hello.
        for (const auto& [other, session] : sockets)
            if (session->accepted && !session->closing) {
                make_controller(other);
                break;
            }
    }
}

void WebServer::Impl::make_controller(int id) {
    const int previous = controller_id.exchange(id);
    if (previous == id) return;
    const auto announce = [&](int client, bool controller) {
        const auto found = sockets.find(client);
        if (found != sockets.end() && handler.hello)
            found->second->send_text(handler.hello(client, controller), false);
    };
    if (previous != 0) announce(previous, false);
    announce(id, true);
}

void WebServer::Impl::update_ready() {
    int count = 0;
    for (const auto& [id, session] : sockets)
        if (session->accepted && !session->closing && session->flow.can_take_frame()) ++count;
    ready = count;
}

void WebServer::Impl::close_everything() {
    stopping = true;
    beast::error_code ignored;
    acceptor.close(ignored);
    for (const auto& session : http_sessions)
        session->stream.close();
    http_sessions.clear();
    for (const auto& [id, session] : sockets)
        session->drop();
    sockets.clear();
    connected = 0;
    ready = 0;
    controller_id = 0;
}

// ---------------------------------------------------------------------------------------------

WebServer::WebServer(WebServerConfig config, WebServerHandler handler)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(handler))) {
    impl_->listen();
}

WebServer::~WebServer() {
    stop();
}

int WebServer::port() const {
    return impl_->bound_port;
}

void WebServer::start() {
    if (impl_->thread.joinable() || impl_->stopping) return;
    impl_->work.emplace(asio::make_work_guard(impl_->context));
    impl_->accept();
    impl_->thread = std::thread([impl = impl_.get()] { impl->context.run(); });
}

void WebServer::stop() {
    if (!impl_->thread.joinable()) {
        if (!impl_->stopping) impl_->close_everything();
        return;
    }
    // Everything is closed on the network thread; the handlers still queued are destroyed
    // with the io_context (they hold the sessions, which then go).
    asio::post(impl_->context, [impl = impl_.get()] {
        impl->close_everything();
        impl->context.stop();
    });
    impl_->thread.join();
    impl_->work.reset();
}

void WebServer::publish_frame(std::shared_ptr<const std::string> message, std::uint32_t number) {
    asio::post(impl_->context, [impl = impl_.get(), message = std::move(message), number] {
        if (impl->stopping) return;
        impl->latest_frame = message;
        impl->latest_number = number;
        for (const auto& [id, session] : impl->sockets)
            if (session->accepted) session->offer_frame(message, number);
        impl->update_ready();
    });
}

bool WebServer::client_ready() const {
    return impl_->ready.load() > 0;
}

int WebServer::clients() const {
    return impl_->connected.load();
}

int WebServer::controller() const {
    return impl_->controller_id.load();
}

void WebServer::send_text(int client, std::string json) {
    asio::post(impl_->context, [impl = impl_.get(), client, json = std::move(json)]() mutable {
        const auto found = impl->sockets.find(client);
        if (found != impl->sockets.end() && found->second->accepted)
            found->second->send_text(std::move(json), false);
    });
}

void WebServer::broadcast_text(std::string json, bool is_status) {
    asio::post(impl_->context, [impl = impl_.get(), json = std::move(json), is_status] {
        // Copied first: a client whose queue is full closes, which changes the map.
        std::vector<std::shared_ptr<Impl::WebSocketSession>> clients;
        for (const auto& [id, session] : impl->sockets)
            if (session->accepted) clients.push_back(session);
        for (const auto& session : clients)
            session->send_text(json, is_status);
    });
}

void WebServer::set_downloads(std::vector<Download> files) {
    asio::post(impl_->context, [impl = impl_.get(), files = std::move(files)]() mutable {
        impl->downloads = std::move(files);
    });
}

} // namespace hmps::serve
