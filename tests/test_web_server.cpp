// The network side of `hmps serve` in-process on port 0 (SERVE.md §4.3, 4.9, 4.10), driven by
// the Beast test client as a browser would drive it, and as an attacker would.
#include "app/errors.hpp"
#include "app/serve_protocol.hpp"
#include "app/web_server.hpp"
#include "tests/websocket_client.hpp"

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

using namespace hmps;
using namespace hmps::serve;
using hmps::test::HttpResponse;
using hmps::test::WebSocketClient;
using hmps::test::WebSocketOptions;
using namespace std::chrono_literals;

namespace {

constexpr std::string_view page = "<!doctype html><title>hmps</title>";
constexpr std::string_view script = "console.log('hmps');";
constexpr std::string_view style = "canvas { width: 100%; }";
const std::string token = "0123456789abcdef0123456789abcdef";

// What the server handed to the glue, from the network thread.
struct Recorder {
    std::mutex mutex;
    std::vector<std::pair<int, ClientMessage>> messages;
    std::vector<int> closed;
    std::atomic<int> ready_calls{0};

    WebServerHandler handler() {
        WebServerHandler out;
        out.hello = [](int client, bool controller) {
            return std::string(R"({"type":"hello","role":")") +
                   (controller ? "controller" : "viewer") + R"(","client":)" +
                   std::to_string(client) + "}";
        };
        out.message = [this](int client, ClientMessage message) {
            std::lock_guard lock(mutex);
            messages.emplace_back(client, std::move(message));
        };
        out.closed = [this](int client) {
            std::lock_guard lock(mutex);
            closed.push_back(client);
        };
        out.ready = [this] { ++ready_calls; };
        return out;
    }

    std::size_t message_count() {
        std::lock_guard lock(mutex);
        return messages.size();
    }
    bool has_closed(int client) {
        std::lock_guard lock(mutex);
        return std::find(closed.begin(), closed.end(), client) != closed.end();
    }
};

template <typename Condition> bool eventually(Condition condition) {
    for (int i = 0; i < 400; ++i) {
        if (condition()) return true;
        std::this_thread::sleep_for(5ms);
    }
    return condition();
}

WebServerConfig test_config() {
    WebServerConfig config;
    config.port = 0;
    config.token = token;
    config.frame_width = 640;
    config.frame_height = 360;
    config.max_clients = 3;
    config.assets = {page, script, style};
    return config;
}

struct TestServer {
    Recorder recorder;
    WebServer server;
    std::string host;

    explicit TestServer(WebServerConfig config = test_config())
        : server(std::move(config), recorder.handler()),
          host("127.0.0.1:" + std::to_string(server.port())) {
        server.start();
    }

    HttpResponse get(const std::string& target, const hmps::test::Headers& headers = {},
                     const std::string& host_header = "") {
        return hmps::test::http_request("127.0.0.1", server.port(), "GET", target,
                                        host_header.empty() ? host : host_header, headers);
    }

    WebSocketOptions browser() const {
        WebSocketOptions options;
        options.host = host;
        options.origin = "http://" + host;
        options.cookie = "hmps_token=" + token;
        return options;
    }

    int connect(WebSocketClient& client, const WebSocketOptions& options,
                HttpResponse* response = nullptr) {
        return client.connect("127.0.0.1", server.port(), options, response);
    }

    void publish(std::uint32_t number) {
        FrameHeader header;
        header.frame = number;
        header.width = 640;
        header.height = 360;
        server.publish_frame(
            std::make_shared<const std::string>(encode_frame(header, "\xFF\xD8 jpeg")), number);
    }
};

// The next text message's JSON text; fails the test if a frame or nothing comes.
std::string next_text(WebSocketClient& client) {
    const auto message = client.read(2s);
    REQUIRE(message);
    REQUIRE_FALSE(message->binary);
    return message->data;
}

std::uint32_t next_frame(WebSocketClient& client) {
    for (;;) {
        const auto message = client.read(2s);
        REQUIRE(message);
        if (!message->binary) continue; // status and other texts
        const auto header = decode_frame_header(message->data);
        REQUIRE(header);
        return header->frame;
    }
}

// Binary messages until `quiet` passes without any.
int frames_until_quiet(WebSocketClient& client, std::chrono::milliseconds quiet) {
    int frames = 0;
    while (const auto message = client.read(quiet))
        frames += message->binary ? 1 : 0;
    return frames;
}

bool closes(WebSocketClient& client) {
    for (int i = 0; i < 20 && !client.closed(); ++i)
        client.read(100ms);
    return client.closed();
}

void check_security_headers(const HttpResponse& response) {
    CHECK(response.header("content-security-policy") ==
          "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob:; "
          "connect-src 'self'; frame-ancestors 'none'");
    CHECK(response.header("x-content-type-options") == "nosniff");
    CHECK(response.header("cache-control") == "no-store");
}

} // namespace

TEST_CASE("the page, its script and style are served with the security headers",
          "[serve][web_server]") {
    TestServer test;
    const auto index = test.get("/");
    CHECK(index.status == 200);
    CHECK(index.body == page);
    CHECK(index.header("content-type") == "text/html; charset=utf-8");
    check_security_headers(index);
    const auto js = test.get("/app.js");
    CHECK(js.status == 200);
    CHECK(js.body == script);
    CHECK(js.header("content-type") == "text/javascript; charset=utf-8");
    const auto css = test.get("/app.css");
    CHECK(css.body == style);
    CHECK(css.header("content-type") == "text/css; charset=utf-8");
    // Refusals carry the headers too.
    const auto missing = test.get("/nothing");
    CHECK(missing.status == 404);
    check_security_headers(missing);
    const auto post =
        hmps::test::http_request("127.0.0.1", test.server.port(), "POST", "/", test.host);
    CHECK(post.status == 405);
    CHECK(post.header("allow") == "GET");
    check_security_headers(post);
    CHECK(test.get("/ws").status == 426); // a plain GET of the WebSocket's address
}

TEST_CASE("the token in the address becomes an HttpOnly SameSite=Strict cookie and a 303 to /",
          "[serve][web_server]") {
    TestServer test;
    const auto response = test.get("/?token=" + token);
    CHECK(response.status == 303);
    CHECK(response.header("location") == "/");
    CHECK(response.header("set-cookie") ==
          "hmps_token=" + token + "; HttpOnly; SameSite=Strict; Path=/");
    check_security_headers(response);
    const auto wrong = test.get("/?token=" + std::string(32, '0'));
    CHECK(wrong.status == 403);
    CHECK(wrong.header("set-cookie").empty());
}

TEST_CASE("Host and Origin are checked on every request and on the upgrade",
          "[serve][web_server]") {
    TestServer test;
    const std::string port = std::to_string(test.server.port());
    CHECK(test.get("/", {}, "evil.example:" + port).status == 403); // DNS rebinding
    CHECK(test.get("/", {}, "127.0.0.1:1").status == 403);
    CHECK(test.get("/", {}, "localhost:" + port).status == 200);
    CHECK(test.get("/", {{"Origin", "http://evil.example"}}).status == 403);
    CHECK(test.get("/", {{"Origin", "http://" + test.host}}).status == 200);

    WebSocketClient foreign;
    auto options = test.browser();
    options.origin = "http://evil.example";
    HttpResponse refusal;
    CHECK(test.connect(foreign, options, &refusal) == 403);
    check_security_headers(refusal);
    WebSocketClient no_origin;
    options.origin.clear();
    CHECK(test.connect(no_origin, options) == 403);
    WebSocketClient rebinding;
    options = test.browser();
    options.host = "evil.example:" + port;
    options.origin = "http://evil.example:" + port;
    CHECK(test.connect(rebinding, options) == 403);

    WebSocketClient same_origin;
    HttpResponse accepted;
    CHECK(test.connect(same_origin, test.browser(), &accepted) == 101);
    CHECK(accepted.header("sec-websocket-protocol") == "hmps.v1");
    check_security_headers(accepted);
}

TEST_CASE("the WebSocket needs the token, by cookie or in the address, and the subprotocol",
          "[serve][web_server]") {
    TestServer test;
    auto options = test.browser();
    options.cookie.clear();
    WebSocketClient no_token;
    CHECK(test.connect(no_token, options) == 403);
    WebSocketClient wrong_cookie;
    options.cookie = "hmps_token=" + std::string(32, 'f');
    CHECK(test.connect(wrong_cookie, options) == 403);
    WebSocketClient by_query;
    options.cookie.clear();
    options.target = "/ws?token=" + token;
    CHECK(test.connect(by_query, options) == 101);
    WebSocketClient no_subprotocol;
    options = test.browser();
    options.subprotocol.clear();
    CHECK(test.connect(no_subprotocol, options) == 400);
    WebSocketClient elsewhere;
    options = test.browser();
    options.target = "/socket";
    CHECK(test.connect(elsewhere, options) == 404);
    CHECK(eventually([&] { return test.server.clients() == 1; }));
}

TEST_CASE("downloads: only names from the server's list, with the token, as attachments",
          "[serve][web_server]") {
    const auto folder = std::filesystem::temp_directory_path() / "hmps_test_web_server_downloads";
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    const auto file = folder / "summary.json";
    std::ofstream(file) << R"({"steps": 10})";
    std::ofstream(folder / "secret.txt") << "not listed";

    TestServer test;
    test.server.set_downloads({{"summary.json", file, "summary"}});
    const hmps::test::Headers cookie{{"Cookie", "hmps_token=" + token}};
    HttpResponse served;
    CHECK(eventually([&] {
        served = test.get("/download/summary.json", cookie);
        return served.status == 200;
    }));
    CHECK(served.body == R"({"steps": 10})");
    CHECK(served.header("content-disposition") == "attachment; filename=\"summary.json\"");
    CHECK(served.header("content-type") == "application/json");
    check_security_headers(served);
    CHECK(test.get("/download/summary.json?token=" + token).status == 200);

    CHECK(test.get("/download/summary.json").status == 403);
    CHECK(test.get("/download/summary.json", {{"Cookie", "hmps_token=nope"}}).status == 403);
    CHECK(test.get("/download/secret.txt", cookie).status == 404);
    CHECK(test.get("/download/../secret.txt", cookie).status == 404);
    CHECK(test.get("/download/..%2Fsecret.txt", cookie).status == 404);
    CHECK(test.get("/download/..%2F..%2Fetc%2Fpasswd", cookie).status == 404);
    CHECK(test.get("/download/x/../summary.json", cookie).status == 404);
    CHECK(test.get("/download/", cookie).status == 404);
    std::filesystem::remove_all(folder);
}

TEST_CASE("requests over the header or body limit are refused", "[serve][web_server]") {
    TestServer test;
    const auto response = test.get("/", {{"X-Padding", std::string(9 * 1024, 'x')}});
    CHECK(response.status == 431);
    check_security_headers(response);
    // A body over 8 KiB is refused from its announced length, before any of it is read.
    CHECK(test.get("/", {{"Content-Length", "9000"}}).status == 413);
}

TEST_CASE("a stalled client gets exactly in_flight frames while another goes on",
          "[serve][web_server]") {
    TestServer test;
    WebSocketClient acking, stalled;
    REQUIRE(test.connect(acking, test.browser()) == 101);
    REQUIRE(test.connect(stalled, test.browser()) == 101);
    CHECK(next_text(acking).find(R"("role":"controller")") != std::string::npos);
    CHECK(next_text(stalled).find(R"("role":"viewer")") != std::string::npos);
    REQUIRE(eventually([&] { return test.server.clients() == 2; }));
    CHECK(test.server.client_ready());

    const int published = 8;
    for (std::uint32_t n = 1; n <= published; ++n) {
        test.publish(n);
        const std::uint32_t received = next_frame(acking);
        CHECK(received == n);
        acking.send_text(ack_message(received));
    }
    CHECK(frames_until_quiet(stalled, 300ms) == 2);
    // The acking client can still take frames; the frame thread is told so.
    CHECK(eventually([&] { return test.server.client_ready(); }));
    CHECK(eventually([&] { return test.recorder.ready_calls.load() >= published; }));

    // The stalled client acks at last and gets the newest frame, not the ones it missed.
    stalled.send_text(ack_message(2));
    CHECK(next_frame(stalled) == published);
}

TEST_CASE("a view message changes the client's frames in flight", "[serve][web_server]") {
    TestServer test;
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    next_text(client);
    client.send_text(R"({"type":"view","quality":70,"max_fps":30,"in_flight":3})");
    REQUIRE(eventually([&] { return test.recorder.message_count() == 1; }));
    for (std::uint32_t n = 1; n <= 3; ++n) {
        test.publish(n);
        CHECK(next_frame(client) == n);
    }
    test.publish(4);
    CHECK(frames_until_quiet(client, 200ms) == 0); // 3 in flight: the fourth waits
    client.send_text(ack_message(1));
    CHECK(next_frame(client) == 4);
    std::lock_guard lock(test.recorder.mutex);
    CHECK(std::get<ViewPreferences>(test.recorder.messages[0].second).in_flight == 3);
}

TEST_CASE("a message over 64 KiB closes that client only", "[serve][web_server]") {
    TestServer test;
    WebSocketClient good, oversize;
    REQUIRE(test.connect(good, test.browser()) == 101);
    REQUIRE(test.connect(oversize, test.browser()) == 101);
    next_text(good);
    next_text(oversize);
    oversize.send_text(std::string(70 * 1024, ' '));
    CHECK(closes(oversize));
    CHECK(eventually([&] { return test.server.clients() == 1; }));
    CHECK(test.recorder.has_closed(2));
    test.publish(1);
    CHECK(next_frame(good) == 1);
    good.send_text(ack_message(1));
    test.publish(2);
    CHECK(next_frame(good) == 2);
}

TEST_CASE("bad messages get an error each, and the fifth closes the client",
          "[serve][web_server]") {
    TestServer test;
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    next_text(client);
    client.send_text("{not json");
    CHECK(next_text(client) == R"({"type":"error","message":"malformed JSON"})");
    client.send_text(R"({"type":"input","seq":1,"events":[{"e":"move","x":641,"y":0}]})");
    CHECK(next_text(client) ==
          R"({"type":"error","message":"input event 0: \"x\" 641 is outside the frame 0..640"})");
    for (int i = 0; i < 3; ++i)
        client.send_text(R"({"type":"nonsense"})");
    CHECK(closes(client));
    CHECK(eventually([&] { return test.recorder.has_closed(1); }));
    CHECK(test.recorder.message_count() == 0); // nothing reached the glue
}

TEST_CASE("a client sending faster than the rate limit is closed", "[serve][web_server]") {
    auto config = test_config();
    config.max_messages_per_second = 20;
    TestServer test(config);
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    next_text(client);
    for (int i = 0; i < 60 && !client.closed(); ++i) {
        try {
            client.send_text(ack_message(0));
        } catch (const std::runtime_error&) {
            break; // closed under us
        }
    }
    CHECK(closes(client));
    CHECK(eventually([&] { return test.recorder.has_closed(1); }));
    CHECK(test.recorder.message_count() <= 30); // the burst of 20 and what 1 s would regain
}

TEST_CASE("the first client controls; viewers may only ack; take_control and a leaving "
          "controller move the role",
          "[serve][web_server]") {
    TestServer test;
    WebSocketClient first, second, third;
    REQUIRE(test.connect(first, test.browser()) == 101);
    CHECK(next_text(first) == R"({"type":"hello","role":"controller","client":1})");
    REQUIRE(test.connect(second, test.browser()) == 101);
    CHECK(next_text(second) == R"({"type":"hello","role":"viewer","client":2})");
    CHECK(test.server.controller() == 1);

    const std::string input = R"({"type":"input","seq":3,"events":[{"e":"move","x":5,"y":5}]})";
    second.send_text(input);
    CHECK(next_text(second).rfind(R"({"type":"error","message":"viewer: )", 0) == 0);
    second.send_text(R"({"type":"command","name":"pause"})");
    CHECK(next_text(second).find("viewer: ") != std::string::npos);
    second.send_text(ack_message(0)); // allowed, forwarded
    REQUIRE(eventually([&] { return test.recorder.message_count() == 1; }));
    first.send_text(input);
    REQUIRE(eventually([&] { return test.recorder.message_count() == 2; }));
    {
        std::lock_guard lock(test.recorder.mutex);
        CHECK(test.recorder.messages[0].first == 2);
        CHECK(std::holds_alternative<Ack>(test.recorder.messages[0].second));
        CHECK(test.recorder.messages[1].first == 1);
        CHECK(std::get<InputBatch>(test.recorder.messages[1].second).seq == 3);
    }

    second.send_text(R"({"type":"command","name":"take_control"})");
    CHECK(next_text(second) == R"({"type":"hello","role":"controller","client":2})");
    CHECK(next_text(first) == R"({"type":"hello","role":"viewer","client":1})");
    CHECK(test.server.controller() == 2);
    REQUIRE(eventually([&] { return test.recorder.message_count() == 3; }));
    {
        std::lock_guard lock(test.recorder.mutex);
        CHECK(test.recorder.messages[2].first == 2);
        CHECK(std::get<Command>(test.recorder.messages[2].second).name == "take_control");
    }

    REQUIRE(test.connect(third, test.browser()) == 101);
    CHECK(next_text(third) == R"({"type":"hello","role":"viewer","client":3})");
    second.close();
    CHECK(eventually([&] { return test.recorder.has_closed(2); }));
    // The earliest client left becomes the controller.
    CHECK(next_text(first) == R"({"type":"hello","role":"controller","client":1})");
    CHECK(test.server.controller() == 1);
    CHECK(frames_until_quiet(third, 100ms) == 0); // and the third heard nothing of it
}

TEST_CASE("more clients than max_clients get 503", "[serve][web_server]") {
    auto config = test_config();
    config.max_clients = 2;
    TestServer test(config);
    WebSocketClient a, b, c;
    REQUIRE(test.connect(a, test.browser()) == 101);
    REQUIRE(test.connect(b, test.browser()) == 101);
    CHECK(test.connect(c, test.browser()) == 503);
    a.close();
    CHECK(eventually([&] { return test.server.clients() == 1; }));
    WebSocketClient d;
    CHECK(test.connect(d, test.browser()) == 101);
}

TEST_CASE("a new client gets the latest frame at once, and texts reach the clients",
          "[serve][web_server]") {
    TestServer test;
    test.publish(5);
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    next_text(client); // hello first
    CHECK(next_frame(client) == 5);
    test.server.broadcast_text(R"({"type":"status","frame":5})", true);
    CHECK(next_text(client) == R"({"type":"status","frame":5})");
    test.server.send_text(1, R"({"type":"recorded","name":"recording-001.mp4"})");
    CHECK(next_text(client) == R"({"type":"recorded","name":"recording-001.mp4"})");
    test.server.send_text(99, R"({"type":"error","message":"nobody"})"); // no such client
    CHECK_FALSE(client.read(100ms));
}

TEST_CASE("the server's sockets are close-on-exec, and a busy port is an InputError",
          "[serve][web_server]") {
    TestServer test;
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    REQUIRE(eventually([&] { return test.server.clients() == 1; }));
    // The listening socket and the accepted connection have the server's port as local port.
    int server_sockets = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
        const int descriptor = std::stoi(entry.path().filename().string());
        sockaddr_storage address{};
        socklen_t length = sizeof address;
        if (::getsockname(descriptor, reinterpret_cast<sockaddr*>(&address), &length) != 0)
            continue;
        if (address.ss_family != AF_INET) continue;
        const auto& ipv4 = reinterpret_cast<const sockaddr_in&>(address);
        if (ntohs(ipv4.sin_port) != test.server.port()) continue;
        ++server_sockets;
        CHECK((::fcntl(descriptor, F_GETFD) & FD_CLOEXEC) != 0);
    }
    CHECK(server_sockets == 2);

    auto config = test_config();
    config.port = test.server.port();
    try {
        WebServer second(config, {});
        FAIL("a second server on the same port");
    } catch (const InputError& error) {
        CHECK(std::string(error.what())
                  .rfind("--port " + std::to_string(config.port) + ": address already in use", 0) ==
              0);
    }
    config.port = 0;
    config.bind = "not-an-address";
    CHECK_THROWS_WITH(WebServer(config, {}),
                      "--bind not-an-address: not an IP address (e.g. 127.0.0.1, ::1 or 0.0.0.0)");
}

TEST_CASE("stop closes the clients and returns at once", "[serve][web_server]") {
    TestServer test;
    WebSocketClient client;
    REQUIRE(test.connect(client, test.browser()) == 101);
    next_text(client);
    const auto start = std::chrono::steady_clock::now();
    test.server.stop();
    CHECK(std::chrono::steady_clock::now() - start < 1s);
    CHECK(closes(client));
    test.server.stop(); // twice is fine
    CHECK_THROWS(hmps::test::http_request("127.0.0.1", test.server.port(), "GET", "/", test.host));
}
