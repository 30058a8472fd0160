// The messages of `hmps serve`'s WebSocket (SERVE.md §4.3): the binary frame header the server
// sends before each JPEG, and the JSON text messages a client may send, parsed and checked here
// so that nothing unchecked reaches the simulation or the frame thread.
#pragma once

#include "render/input_event.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hmps::serve {

inline constexpr int protocol_version = 1;
inline constexpr std::string_view websocket_subprotocol = "hmps.v1";
inline constexpr std::uint32_t frame_magic = 0x46504D48; // "HMPF" read as little-endian bytes
inline constexpr std::size_t frame_header_bytes = 32;
inline constexpr std::size_t max_client_message_bytes = 64 * 1024;
inline constexpr std::size_t max_events_per_batch = 256;
inline constexpr long long max_step_count = 1000000;

enum FrameFlag : std::uint32_t {
    frame_still = 1,
    frame_recording = 2,
    frame_paused = 4,
    frame_failure = 8
};

struct FrameHeader {
    std::uint32_t frame = 0;
    std::uint16_t width = 0, height = 0;
    std::uint32_t input_seq = 0; // the last input batch applied before the frame was drawn
    std::uint32_t flags = 0;     // FrameFlag bits
    double time = 0;             // simulated time of the drawn state (s)
};

// The binary WebSocket message: the 32-byte little-endian header, then the JPEG bytes.
std::string encode_frame(const FrameHeader& header, std::string_view jpeg);
// The header of a binary message; nullopt when it is not a frame (too short, wrong magic or
// version, header length below 32 or beyond the message).
std::optional<FrameHeader> decode_frame_header(std::string_view message);

struct Ack {
    std::uint32_t frame = 0;
};
struct InputBatch {
    std::uint32_t seq = 0;
    std::vector<render::InputEvent> events;
};
struct Command {
    std::string name;    // one of command_names
    long long count = 1; // step: 1..max_step_count
};
struct SetParameter {
    std::string key, value;
};
struct ViewPreferences {
    int quality = 80, max_fps = 30, in_flight = 2;
};
using ClientMessage = std::variant<Ack, InputBatch, Command, SetParameter, ViewPreferences>;

inline constexpr std::string_view command_names[] = {
    "pause",       "resume",       "step",     "reset",      "record_start",
    "record_stop", "save_outputs", "save_vtk", "reset_view", "take_control"};

struct ProtocolError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One-line ProtocolError for malformed JSON, a missing or wrong-typed field, an unknown type,
// command or event, a non-finite number, a coordinate outside the frame (0..width x 0..height,
// edges included), more than 256 events, a view value or key index out of range. Fields the
// protocol does not know are ignored; an event's "m" (modifiers) may be left out (none).
ClientMessage parse_client_message(std::string_view text, int width, int height);

// JSON text builders (one object each, "type" first).
std::string error_message(const std::string& message); // {"type":"error","message":...}
std::string ack_message(std::uint32_t frame);          // what a client sends (tests, bench)
std::string input_message(const InputBatch& batch);    // what a client sends (tests, bench)

// The Content-Type of a download by its file name's extension (application/octet-stream when
// unknown).
std::string_view content_type_for(std::string_view file_name);

} // namespace hmps::serve
