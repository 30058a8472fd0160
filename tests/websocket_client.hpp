// A small synchronous HTTP and WebSocket client on Boost.Beast for the server's tests and the
// serve benchmark: it sends what a browser sends (Host, Origin, Cookie, the subprotocol) or
// deliberately something else, and reads with a timeout.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hmps::test {

struct HttpResponse {
    int status = 0;
    std::map<std::string, std::string> headers; // names in lowercase
    std::string body;
    std::string header(const std::string& lowercase_name) const;
};

using Headers = std::vector<std::pair<std::string, std::string>>;

// One request on a fresh connection to address:port. `host` is the Host header; the target is
// sent as given (no normalisation, so traversal attempts reach the server as written).
HttpResponse http_request(const std::string& address, int port, const std::string& method,
                          const std::string& target, const std::string& host,
                          const Headers& headers = {});

struct WebSocketOptions {
    std::string host;   // Host header, e.g. "127.0.0.1:8765"
    std::string origin; // Origin header; empty: none
    std::string cookie; // Cookie header; empty: none
    std::string target = "/ws";
    std::string subprotocol = "hmps.v1"; // empty: none offered
};

class WebSocketClient {
  public:
    struct Message {
        bool binary = false;
        std::string data;
    };

    WebSocketClient();
    ~WebSocketClient();
    WebSocketClient(const WebSocketClient&) = delete;
    WebSocketClient& operator=(const WebSocketClient&) = delete;

    // Connects and upgrades; returns the HTTP status of the answer (101 on success, else the
    // refusal's status; 0 when the connection failed). `response` gets the answer.
    int connect(const std::string& address, int port, const WebSocketOptions& options,
                HttpResponse* response = nullptr);

    // The next message, or nullopt after `timeout` (the read stays pending for the next call)
    // or when the connection closed (closed() then tells).
    std::optional<Message> read(std::chrono::milliseconds timeout);
    void send_text(const std::string& text); // throws std::runtime_error when closed
    bool closed() const;
    void close();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// http://HOST:PORT/?token=T split into its parts (throws std::runtime_error otherwise).
struct ServerUrl {
    std::string address;
    int port = 0;
    std::string token;
};
ServerUrl parse_server_url(const std::string& url);

} // namespace hmps::test
