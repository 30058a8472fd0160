// `hmps serve` in-process (app/serve.hpp), driven by a Beast WebSocket client as a browser
// would drive it, without a browser: the hello, frames that decode to the announced size, a
// rejected `set` answered with the scene reader's own message, a live edit that shows in the
// summary, and a recording started and stopped from the client that leaves an mp4 ffprobe
// reads.
#include "app_test_support.hpp"
#include "cli_test_support.hpp"
#include "websocket_client.hpp"

#include "app/errors.hpp"
#include "app/serve.hpp"
#include "app/serve_protocol.hpp"
#include "app/session.hpp"
#include "render/jpeg.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

namespace hmps::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

// The server on a thread of its own, stopped and joined at the end of the test.
class ServerThread {
  public:
    explicit ServerThread(const CommandOptions& options) : server_(options) {
        thread_ = std::thread([this] { exit_code_ = server_.serve(); });
    }
    ~ServerThread() { stop(); }
    int stop() {
        if (thread_.joinable()) {
            server_.stop();
            thread_.join();
        }
        return exit_code_;
    }
    serve::LiveServer& server() { return server_; }

  private:
    serve::LiveServer server_;
    std::thread thread_;
    int exit_code_ = -1;
};

// A client authenticated as the page is: the token as a cookie, the page's own Origin.
struct Page {
    WebSocketClient socket;
    std::vector<json> texts; // every text message, in order
    int frames = 0;
    serve::FrameHeader last_header;
    std::string last_jpeg;

    explicit Page(serve::LiveServer& server) {
        const std::string host = "127.0.0.1:" + std::to_string(server.port());
        REQUIRE(socket.connect("127.0.0.1", server.port(),
                               {.host = host,
                                .origin = "http://" + host,
                                .cookie = "hmps_token=" + server.token()}) == 101);
    }
    void send(const json& message) { socket.send_text(message.dump()); }

    // Reads (acknowledging every frame) until `done` holds for a text message, or for the
    // frames read, or until the deadline.
    bool read_until(const std::function<bool(const json&)>& done, std::chrono::seconds limit) {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < deadline) {
            const auto message = socket.read(200ms);
            if (!message) {
                if (socket.closed()) return false;
                continue;
            }
            if (message->binary) {
                const auto header = serve::decode_frame_header(message->data);
                REQUIRE(header);
                last_header = *header;
                last_jpeg = message->data.substr(serve::frame_header_bytes);
                ++frames;
                send({{"type", "ack"}, {"frame", header->frame}});
                if (done(json())) return true;
                continue;
            }
            const json text = json::parse(message->data);
            texts.push_back(text);
            if (done(text)) return true;
        }
        return false;
    }
};

CommandOptions cantilever_options(const ScratchDirectory& out) {
    CommandOptions options;
    options.scene = cantilever_path;
    options.port = 0;
    options.out = out.path().string();
    options.overrides = {"render.width=320", "render.height=180"};
    return options;
}

bool is_type(const json& message, const char* type) {
    return message.is_object() && message.value("type", "") == type;
}

} // namespace

TEST_CASE("hmps serve: hello, frames of the announced size, and a clean stop that writes the "
          "outputs",
          "[serve][integration]") {
    ScratchDirectory out;
    ServerThread thread(cantilever_options(out));
    Page page(thread.server());

    REQUIRE(page.read_until([](const json& m) { return is_type(m, "hello"); }, 10s));
    const json& hello = page.texts.back();
    CHECK(hello["role"] == "controller");
    CHECK(hello["scene"] == "cantilever");
    CHECK(hello["width"] == 320);
    CHECK(hello["height"] == 180);
    CHECK(hello["masters"] == 31 * 31);

    // Paused and untouched, it sends the first frame, then after 300 ms of quiet one still
    // frame (flag 1), and then nothing: frames are drawn only when something changed.
    REQUIRE(page.read_until(
        [&](const json&) {
            return page.frames >= 1 && (page.last_header.flags & serve::frame_still);
        },
        20s));
    const int frames_when_still = page.frames;
    CHECK(frames_when_still == 2);
    // It starts paused at t = 0.
    CHECK((page.last_header.flags & serve::frame_paused) != 0);
    CHECK(page.last_header.time == 0.0);
    CHECK_FALSE(page.read_until([&](const json&) { return page.frames > frames_when_still; }, 1s));

    // An input batch draws a frame that says it applied the batch.
    page.send(json::parse(R"({"type":"input","seq":7,"events":[{"e":"move","x":100,"y":90}]})"));
    REQUIRE(page.read_until([&](const json&) { return page.last_header.input_seq >= 7; }, 20s));
    CHECK(page.last_header.width == 320);
    CHECK(page.last_header.height == 180);
    CHECK((page.last_header.flags & serve::frame_still) == 0);
    REQUIRE(page.last_jpeg.size() > 2);
    CHECK(static_cast<unsigned char>(page.last_jpeg[0]) == 0xFF);
    CHECK(static_cast<unsigned char>(page.last_jpeg[1]) == 0xD8);
    const render::Image image = render::decode_jpeg(page.last_jpeg);
    CHECK(image.width == 320);
    CHECK(image.height == 180);

    CHECK(thread.stop() == exit_ok);
    CHECK(std::filesystem::exists(out.path() / "summary.json"));
    CHECK(std::filesystem::exists(out.path() / "timeseries.csv"));
}

TEST_CASE("hmps serve: a set outside the key's range gets the scene reader's message, a "
          "refused key says what is allowed, a live edit lands in summary.json",
          "[serve][integration]") {
    ScratchDirectory out;
    ServerThread thread(cantilever_options(out));
    Page page(thread.server());
    REQUIRE(page.read_until([](const json& m) { return is_type(m, "hello"); }, 10s));

    // The reference: what the scene reader says of the same value.
    std::string reader_message;
    try {
        Session session(cantilever_path);
        session.set("material.poisson", "0.6");
    } catch (const InputError& error) {
        reader_message = error.what();
    }
    REQUIRE_FALSE(reader_message.empty());
    page.send({{"type", "set"}, {"key", "material.poisson"}, {"value", "0.6"}});
    REQUIRE(page.read_until([](const json& m) { return is_type(m, "error"); }, 10s));
    CHECK(page.texts.back()["message"] == reader_message);

    page.send({{"type", "set"}, {"key", "shell.spacing"}, {"value", "0.5"}});
    REQUIRE(page.read_until([](const json& m) { return is_type(m, "error"); }, 10s));
    const std::string refused = page.texts.back()["message"];
    CHECK(refused.find("shell.spacing") != std::string::npos);
    CHECK(refused.find("allowed") != std::string::npos);

    page.send({{"type", "set"}, {"key", "damping.mass"}, {"value", "2.5"}});
    REQUIRE(page.read_until(
        [](const json& m) {
            return is_type(m, "status") && m["parameters"].value("damping.mass", 0.0) == 2.5;
        },
        10s));
    page.send({{"type", "command"}, {"name", "save_outputs"}});
    REQUIRE(page.read_until(
        [](const json& m) {
            if (!is_type(m, "outputs")) return false;
            for (const json& file : m["files"])
                if (file["name"] == "summary.json") return true;
            return false;
        },
        10s));
    const std::string changes = read_text((out.path() / "changes.jsonl").string());
    CHECK(changes.find("damping.mass") != std::string::npos);
    CHECK(changes.find("2.5") != std::string::npos);
    CHECK(read_text((out.path() / "summary.json").string()).find("damping.mass") !=
          std::string::npos);
}

TEST_CASE("hmps serve: record_start and record_stop from the client give an mp4 in the output "
          "folder and the download list",
          "[serve][integration][movie]") {
    ScratchDirectory out;
    ServerThread thread(cantilever_options(out));
    Page page(thread.server());
    REQUIRE(page.read_until([](const json& m) { return is_type(m, "hello"); }, 10s));

    page.send({{"type", "command"}, {"name", "record_start"}});
    page.send({{"type", "command"}, {"name", "resume"}});
    // A second of movie at the scene's 30 frames/s and time scale 1.
    REQUIRE(page.read_until(
        [](const json& m) {
            return is_type(m, "status") && m["recording"]["active"] == true &&
                   m["recording"]["frames"].get<int>() >= 30;
        },
        60s));
    page.send({{"type", "command"}, {"name", "record_stop"}});
    REQUIRE(page.read_until([](const json& m) { return is_type(m, "recorded"); }, 60s));
    CHECK(page.texts.back()["name"] == "recording-001.mp4");

    const std::filesystem::path movie = out.path() / "recording-001.mp4";
    REQUIRE(std::filesystem::exists(movie));
    const std::string bytes = read_text(movie.string());
    REQUIRE(bytes.size() > 8);
    CHECK(bytes.substr(4, 4) == "ftyp");
    const std::string command = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
                                shell_quoted(movie.string()) + " 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe);
    char line[256] = {};
    REQUIRE(std::fgets(line, sizeof line, pipe));
    ::pclose(pipe);
    char codec[32] = {};
    int width = 0, height = 0, frames = 0;
    REQUIRE(std::sscanf(line, "%31[^,],%d,%d,%d", codec, &width, &height, &frames) == 4);
    CHECK(std::string(codec) == "h264");
    CHECK(width == 320);
    CHECK(height == 180);
    CHECK(frames >= 30);
    CHECK(thread.stop() == exit_ok);
}

TEST_CASE("hmps serve: bad input is refused before listening", "[serve][cli]") {
    ScratchDirectory out;
    CommandOptions options = cantilever_options(out);
    options.overrides.push_back("material.poisson=0.7");
    CHECK_THROWS_AS(serve::LiveServer(options), InputError);

    options = cantilever_options(out);
    options.overrides = {"render.width=2560", "render.height=1440"};
    CHECK_THROWS_WITH(serve::LiveServer(options), Catch::Contains("1920x1080"));

    options = cantilever_options(out);
    options.bind = "not-an-address";
    CHECK_THROWS_WITH(serve::LiveServer(options), Catch::Contains("--bind"));

    // A port in use: exit 2 with the message, before anything is served.
    serve::LiveServer first(cantilever_options(out));
    ScratchDirectory other_out;
    options = cantilever_options(other_out);
    options.port = first.port();
    CHECK_THROWS_WITH(serve::LiveServer(options), Catch::Contains("--port"));

    const CommandResult result = run_hmps({"serve", cantilever_path, "--port", "70000"});
    CHECK(result.exit_code == exit_bad_input);
    CHECK(result.err.find("--port") != std::string::npos);
    check_one_line_error(result);
}

} // namespace hmps::test
