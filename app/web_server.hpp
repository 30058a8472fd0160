// The network side of `hmps serve` (SERVE.md §4.3, 4.9, 4.10): HTTP routes for the page and the
// downloads, the token cookie, Host and Origin checks, and one WebSocket per client with its
// flow control (ClientFlow), on one Boost.Asio thread. This header keeps Boost out of every
// file but web_server.cpp (Beast's compile time is large).
#pragma once

#include "app/serve_protocol.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace hmps::serve {

// The page, compiled into the binary (part WEB's web_assets.hpp gives the texts).
struct WebAssets {
    std::string_view page, script, style; // GET /, /app.js, /app.css
};

struct WebServerConfig {
    std::string bind = "127.0.0.1";             // an IP address ("localhost" means 127.0.0.1)
    int port = 8765;                            // 0: any free port (port() tells which)
    std::string token;                          // make_token(); required for /ws and /download/
    int frame_width = 1280, frame_height = 720; // for parse_client_message's coordinate check
    int max_clients = 4;
    bool test_hooks = false;
    WebAssets assets;
    double max_messages_per_second = 200; // per client; more: the client is closed
    int max_bad_messages = 5;             // ProtocolErrors before the client is closed
};

// A file the server wrote, offered as /download/<name>.
struct Download {
    std::string name;
    std::filesystem::path path;
    std::string kind; // e.g. "movie", "timeseries", "summary", "vtk"
};

// All called on the network thread; they must not block (push into a queue and notify).
struct WebServerHandler {
    // The hello JSON text for a client that just connected, or whose role changed (the next
    // client becomes the controller when the controller leaves; take_control swaps roles): a
    // role change is announced by a new hello with the new role.
    std::function<std::string(int client, bool controller)> hello;
    // Every parsed message: Ack and ViewPreferences from any client (the server applies them to
    // the client's flow first), InputBatch, Command and SetParameter from the controller only
    // (a viewer gets an error "viewer: ..." instead), and Command "take_control" from a viewer
    // after it became the controller.
    std::function<void(int client, ClientMessage message)> message;
    std::function<void(int client)> closed; // e.g. release a grab held by it
    std::function<void()> ready; // an ack (or a new client) gave some client room for a frame
};

class WebServer {
  public:
    // Binds and listens (InputError "--port P: address already in use ..." or "--bind A: ...").
    WebServer(WebServerConfig config, WebServerHandler handler);
    ~WebServer(); // stops
    WebServer(const WebServer&) = delete;
    WebServer& operator=(const WebServer&) = delete;

    int port() const; // the bound port (for --port 0)
    void start();     // runs the network thread
    void stop();      // closes every connection and joins the thread; idempotent

    // Thread-safe:
    // encode_frame() bytes, `number` increasing; each client takes it when it has room
    // (newest replaces an unsent one).
    void publish_frame(std::shared_ptr<const std::string> message, std::uint32_t number);
    bool client_ready() const; // some client could take a new frame now
    int clients() const;       // WebSocket clients connected
    int controller() const;    // the controller's client id, 0 when none
    void send_text(int client, std::string json);
    void broadcast_text(std::string json, bool is_status); // a status replaces an unsent status
    void set_downloads(std::vector<Download> files);       // replaces the list

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace hmps::serve
