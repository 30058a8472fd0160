// hmps_serve_client URL [--seconds S] [--input-rate HZ] [--drag] [--resume]
//
// Streams from a running `hmps serve` as a browser would: the token from the printed URL is
// swapped for the cookie (303), the WebSocket opens with the page's Origin and the hmps.v1
// subprotocol, every frame is acknowledged at once, and an input batch (one mouse move, with its
// sequence number) goes out every 1/HZ seconds. Prints one line: frames/s, bytes per frame, and
// the client-side input-to-frame latency, from sending batch k to receiving the first frame whose
// header says input_seq >= k (median and 95th percentile), and the server's own figures from
// its last status: the latency from a batch's arrival to its frame being sent, the draw and
// JPEG milliseconds of a frame and the run's achieved speed. --resume starts the run first.
// The line is key=value pairs; bench/serve runs it and tabulates them.
#include "app/serve_protocol.hpp"
#include "tests/websocket_client.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

using namespace hmps;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
    std::string url;
    double seconds = 10;
    double input_rate = 30; // batches a second (the page sends at most one per animation frame)
    bool drag = false;      // hold the left button: the moves orbit the camera
    bool resume = false;    // start the run (it starts paused)
};

[[noreturn]] void usage_error(const std::string& message) {
    std::fprintf(stderr, "hmps_serve_client: %s\n", message.c_str());
    std::fprintf(stderr, "usage: hmps_serve_client URL [--seconds S] [--input-rate HZ] "
                         "[--drag] [--resume]\n");
    std::exit(2);
}

double positive_number(const char* flag, const char* text) {
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(value) || value <= 0)
        usage_error(std::string(flag) + " " + text + ": expected a positive number");
    return value;
}

Options parse_options(int argc, char** argv) {
    Options options;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        const auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage_error(argument + ": missing its value");
            return argv[++i];
        };
        if (argument == "--seconds")
            options.seconds = positive_number("--seconds", value());
        else if (argument == "--input-rate")
            options.input_rate = positive_number("--input-rate", value());
        else if (argument == "--drag")
            options.drag = true;
        else if (argument == "--resume")
            options.resume = true;
        else if (argument.rfind("--", 0) == 0)
            usage_error(argument + ": unknown flag");
        else if (options.url.empty())
            options.url = argument;
        else
            usage_error(argument + ": one URL only");
    }
    if (options.url.empty())
        usage_error("the server's URL (http://127.0.0.1:P/?token=T) is missing");
    return options;
}

double percentile(std::vector<double> values, double fraction) {
    if (values.empty()) return NAN;
    std::sort(values.begin(), values.end());
    const auto index = static_cast<std::size_t>(std::lround(fraction * (values.size() - 1)));
    return values[index];
}

double milliseconds(Clock::duration duration) {
    return std::chrono::duration<double, std::milli>(duration).count();
}

// The cookie the server sets for the token (the browser's first page load).
std::string cookie_for(const test::ServerUrl& url, const std::string& host) {
    const auto response =
        test::http_request(url.address, url.port, "GET", "/?token=" + url.token, host);
    if (response.status != 303)
        throw std::runtime_error("GET /?token=...: HTTP " + std::to_string(response.status) +
                                 " (expected 303 with the cookie)");
    const std::string set_cookie = response.header("set-cookie");
    return set_cookie.substr(0, set_cookie.find(';'));
}

// A move on a small circle around the point (fx, fy) of the frame, so that every batch moves.
render::InputEvent move_event(int width, int height, std::uint32_t seq) {
    render::InputEvent event;
    event.kind = render::InputEvent::Kind::move;
    const double angle = 0.3 * seq;
    event.x = std::clamp(0.3 * width + 20 * std::cos(angle), 0.0, double(width));
    event.y = std::clamp(0.5 * height + 20 * std::sin(angle), 0.0, double(height));
    return event;
}

} // namespace

int main(int argc, char** argv) {
    const Options options = parse_options(argc, argv);
    try {
        const test::ServerUrl url = test::parse_server_url(options.url);
        const bool ipv6 = url.address.find(':') != std::string::npos;
        const std::string host =
            (ipv6 ? "[" + url.address + "]" : url.address) + ":" + std::to_string(url.port);
        test::WebSocketOptions socket_options;
        socket_options.host = host;
        socket_options.origin = "http://" + host;
        socket_options.cookie = cookie_for(url, host);
        test::WebSocketClient client;
        const int status = client.connect(url.address, url.port, socket_options);
        if (status != 101)
            throw std::runtime_error("WebSocket upgrade: HTTP " + std::to_string(status));

        if (options.resume) client.send_text(R"({"type":"command","name":"resume"})");
        nlohmann::json last_status; // the server's last status
        int width = 0, height = 0;
        const auto input_interval = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / options.input_rate));
        std::deque<std::pair<std::uint32_t, Clock::time_point>>
            waiting; // batches sent, no frame yet
        std::vector<double> latencies;
        std::uint32_t next_seq = 1;
        long long frames = 0, frame_bytes = 0;
        bool pressed = false;
        const auto start = Clock::now();
        const auto end = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(options.seconds));
        auto next_input = start;
        while (Clock::now() < end) {
            const auto now = Clock::now();
            if (width > 0 && now >= next_input) {
                serve::InputBatch batch;
                batch.seq = next_seq++;
                render::InputEvent move = move_event(width, height, batch.seq);
                if (options.drag && !pressed) {
                    render::InputEvent down = move;
                    down.kind = render::InputEvent::Kind::down;
                    batch.events.push_back(down);
                    pressed = true;
                }
                batch.events.push_back(move);
                client.send_text(serve::input_message(batch));
                waiting.emplace_back(batch.seq, Clock::now());
                next_input += input_interval;
                if (next_input < now) next_input = now + input_interval; // behind: no burst
                continue;
            }
            const auto wait = std::min(width > 0 ? next_input : end, end) - now;
            const auto message =
                client.read(std::max(std::chrono::duration_cast<std::chrono::milliseconds>(wait),
                                     std::chrono::milliseconds(1)));
            if (!message) {
                if (client.closed()) throw std::runtime_error("the server closed the connection");
                continue;
            }
            if (!message->binary) { // hello, status, outputs
                nlohmann::json text = nlohmann::json::parse(message->data, nullptr, false);
                if (text.is_object() && text.value("type", "") == "status") last_status = text;
                continue;
            }
            const auto header = serve::decode_frame_header(message->data);
            if (!header) throw std::runtime_error("a binary message that is not a frame");
            const auto received = Clock::now();
            client.send_text(serve::ack_message(header->frame));
            width = header->width;
            height = header->height;
            ++frames;
            frame_bytes += static_cast<long long>(message->data.size() - serve::frame_header_bytes);
            while (!waiting.empty() && waiting.front().first <= header->input_seq) {
                latencies.push_back(milliseconds(received - waiting.front().second));
                waiting.pop_front();
            }
        }
        if (pressed) {
            serve::InputBatch release;
            release.seq = next_seq++;
            render::InputEvent up = move_event(width, height, release.seq);
            up.kind = render::InputEvent::Kind::up;
            release.events.push_back(up);
            client.send_text(serve::input_message(release));
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        const auto figure = [&](const nlohmann::json& value) {
            return value.is_number() ? value.get<double>() : NAN;
        };
        const nlohmann::json none;
        const nlohmann::json& server_latency =
            last_status.contains("input_latency_ms") ? last_status["input_latency_ms"] : none;
        std::printf(
            "frames_per_s=%.1f frames=%lld seconds=%.1f size=%dx%d kb_per_frame=%.1f "
            "client_latency_median_ms=%.1f client_latency_p95_ms=%.1f batches=%zu/%u "
            "server_latency_median_ms=%.1f server_latency_p95_ms=%.1f draw_ms=%.1f "
            "encode_ms=%.2f achieved_speed=%.3g\n",
            frames / elapsed, frames, elapsed, width, height,
            frames ? double(frame_bytes) / frames / 1e3 : 0.0, percentile(latencies, 0.5),
            percentile(latencies, 0.95), latencies.size(), next_seq - 1,
            figure(server_latency.is_object() ? server_latency.value("median", none) : none),
            figure(server_latency.is_object() ? server_latency.value("p95", none) : none),
            figure(last_status.value("draw_ms", none)),
            figure(last_status.value("encode_ms", none)),
            figure(last_status.value("achieved_speed", none)));
        client.close();
        return frames > 0 ? 0 : 1;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "hmps_serve_client: %s\n", error.what());
        return 1;
    }
}
