#include "app/serve_protocol.hpp"

#include "app/number_format.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <limits>

namespace hmps::serve {

namespace {

using nlohmann::json;

template <typename T> void put_le(std::string& out, std::size_t offset, T value) {
    for (std::size_t byte = 0; byte < sizeof(T); ++byte)
        out[offset + byte] =
            static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * byte)) & 0xFF);
}

template <typename T> T get_le(std::string_view in, std::size_t offset) {
    std::uint64_t value = 0;
    for (std::size_t byte = 0; byte < sizeof(T); ++byte)
        value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[offset + byte]))
                 << (8 * byte);
    return static_cast<T>(value);
}

// Where a field sits, for the one-line messages ("input event 3: x ...").
struct Context {
    std::string where;
    [[noreturn]] void fail(const std::string& what) const {
        throw ProtocolError(where.empty() ? what : where + ": " + what);
    }
};

const json& field(const json& object, const char* name, const Context& context) {
    const auto found = object.find(name);
    if (found == object.end()) context.fail(std::string("missing field \"") + name + "\"");
    return *found;
}

// An integer field within [low, high]; floats (3.0 too) are refused: the page sends integers.
long long integer_field(const json& object, const char* name, long long low, long long high,
                        const Context& context) {
    const json& value = field(object, name, context);
    if (!value.is_number_integer())
        context.fail(std::string("\"") + name + "\" must be an integer");
    long long number = 0;
    if (value.is_number_unsigned()) {
        const auto unsigned_value = value.get<std::uint64_t>();
        if (unsigned_value > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
            number = std::numeric_limits<long long>::max();
        else
            number = static_cast<long long>(unsigned_value);
    } else {
        number = value.get<long long>();
    }
    if (number < low || number > high)
        context.fail(std::string("\"") + name + "\" " + std::to_string(number) + " is outside " +
                     std::to_string(low) + ".." + std::to_string(high));
    return number;
}

double number_field(const json& object, const char* name, const Context& context) {
    const json& value = field(object, name, context);
    if (!value.is_number()) context.fail(std::string("\"") + name + "\" must be a number");
    // Always finite: JSON has no NaN or infinity, and the parser refuses a number beyond the
    // double range (1e999) as malformed.
    return value.get<double>();
}

std::string string_field(const json& object, const char* name, const Context& context) {
    const json& value = field(object, name, context);
    if (!value.is_string()) context.fail(std::string("\"") + name + "\" must be a string");
    return value.get<std::string>();
}

// A coordinate in frame pixels; the edges count as inside (the page clamps to them).
double coordinate_field(const json& object, const char* name, int extent, const Context& context) {
    const double value = number_field(object, name, context);
    if (value < 0 || value > extent)
        context.fail(std::string("\"") + name + "\" " + format_number(value) +
                     " is outside the frame 0.." + std::to_string(extent));
    return value;
}

int modifiers_field(const json& event, const Context& context) {
    if (!event.contains("m")) return 0;
    return static_cast<int>(integer_field(event, "m", 0, 15, context));
}

render::InputEvent parse_event(const json& event, int width, int height, const Context& context) {
    if (!event.is_object()) context.fail("must be an object");
    const std::string kind = string_field(event, "e", context);
    render::InputEvent out;
    using Kind = render::InputEvent::Kind;
    const auto position = [&] {
        out.x = coordinate_field(event, "x", width, context);
        out.y = coordinate_field(event, "y", height, context);
        out.modifiers = modifiers_field(event, context);
    };
    if (kind == "move") {
        out.kind = Kind::move;
        position();
    } else if (kind == "down" || kind == "up") {
        out.kind = kind == "down" ? Kind::down : Kind::up;
        position();
        out.button = static_cast<int>(integer_field(event, "b", 0, 2, context));
    } else if (kind == "wheel") {
        out.kind = Kind::wheel;
        position();
        out.wheel = number_field(event, "dy", context);
    } else if (kind == "key") {
        out.kind = Kind::key;
        out.key = static_cast<render::Key>(
            integer_field(event, "k", 0, static_cast<long long>(render::Key::count) - 1, context));
        const json& down = field(event, "d", context);
        if (!down.is_boolean()) context.fail("\"d\" must be true or false");
        out.key_down = down.get<bool>();
        out.modifiers = modifiers_field(event, context);
    } else if (kind == "char") {
        out.kind = Kind::character;
        const long long codepoint = integer_field(event, "c", 1, 0x10FFFF, context);
        if (codepoint >= 0xD800 && codepoint <= 0xDFFF)
            context.fail("\"c\" " + std::to_string(codepoint) + " is a UTF-16 surrogate");
        out.codepoint = static_cast<unsigned>(codepoint);
    } else {
        context.fail("unknown event \"" + kind + "\" (allowed: move down up wheel key char)");
    }
    return out;
}

InputBatch parse_input(const json& message, int width, int height) {
    const Context context{"input"};
    InputBatch batch;
    batch.seq = static_cast<std::uint32_t>(
        integer_field(message, "seq", 0, std::numeric_limits<std::uint32_t>::max(), context));
    const json& events = field(message, "events", context);
    if (!events.is_array()) context.fail("\"events\" must be an array");
    if (events.size() > max_events_per_batch)
        context.fail(std::to_string(events.size()) + " events, at most " +
                     std::to_string(max_events_per_batch) + " in one message");
    batch.events.reserve(events.size());
    for (std::size_t index = 0; index < events.size(); ++index)
        batch.events.push_back(
            parse_event(events[index], width, height, {"input event " + std::to_string(index)}));
    return batch;
}

Command parse_command(const json& message) {
    const Context context{"command"};
    Command command;
    command.name = string_field(message, "name", context);
    if (std::find(std::begin(command_names), std::end(command_names), command.name) ==
        std::end(command_names)) {
        std::string allowed;
        for (const auto name : command_names) {
            if (!allowed.empty()) allowed += ' ';
            allowed += name;
        }
        context.fail("unknown command \"" + command.name + "\" (allowed: " + allowed + ")");
    }
    if (message.contains("count"))
        command.count = integer_field(message, "count", 1, max_step_count, context);
    return command;
}

SetParameter parse_set(const json& message) {
    const Context context{"set"};
    SetParameter set;
    set.key = string_field(message, "key", context);
    if (set.key.empty()) context.fail("\"key\" is empty");
    set.value = string_field(message, "value", context);
    return set;
}

ViewPreferences parse_view(const json& message) {
    const Context context{"view"};
    ViewPreferences view;
    view.quality = static_cast<int>(integer_field(message, "quality", 50, 95, context));
    view.max_fps = static_cast<int>(integer_field(message, "max_fps", 1, 60, context));
    view.in_flight = static_cast<int>(integer_field(message, "in_flight", 1, 4, context));
    return view;
}

} // namespace

std::string encode_frame(const FrameHeader& header, std::string_view jpeg) {
    std::string out(frame_header_bytes + jpeg.size(), '\0');
    put_le<std::uint32_t>(out, 0, frame_magic);
    put_le<std::uint16_t>(out, 4, protocol_version);
    put_le<std::uint16_t>(out, 6, frame_header_bytes);
    put_le<std::uint32_t>(out, 8, header.frame);
    put_le<std::uint16_t>(out, 12, header.width);
    put_le<std::uint16_t>(out, 14, header.height);
    put_le<std::uint32_t>(out, 16, header.input_seq);
    put_le<std::uint32_t>(out, 20, header.flags);
    std::uint64_t time_bits = 0;
    std::memcpy(&time_bits, &header.time, sizeof time_bits);
    put_le<std::uint64_t>(out, 24, time_bits);
    std::copy(jpeg.begin(), jpeg.end(), out.begin() + frame_header_bytes);
    return out;
}

std::optional<FrameHeader> decode_frame_header(std::string_view message) {
    if (message.size() < frame_header_bytes) return std::nullopt;
    if (get_le<std::uint32_t>(message, 0) != frame_magic) return std::nullopt;
    if (get_le<std::uint16_t>(message, 4) != protocol_version) return std::nullopt;
    const auto header_bytes = get_le<std::uint16_t>(message, 6);
    if (header_bytes < frame_header_bytes || header_bytes > message.size()) return std::nullopt;
    FrameHeader header;
    header.frame = get_le<std::uint32_t>(message, 8);
    header.width = get_le<std::uint16_t>(message, 12);
    header.height = get_le<std::uint16_t>(message, 14);
    header.input_seq = get_le<std::uint32_t>(message, 16);
    header.flags = get_le<std::uint32_t>(message, 20);
    const auto time_bits = get_le<std::uint64_t>(message, 24);
    std::memcpy(&header.time, &time_bits, sizeof header.time);
    return header;
}

ClientMessage parse_client_message(std::string_view text, int width, int height) {
    if (text.size() > max_client_message_bytes)
        throw ProtocolError("message of " + std::to_string(text.size()) + " bytes, at most " +
                            std::to_string(max_client_message_bytes));
    const json message = json::parse(text, nullptr, false);
    if (message.is_discarded()) throw ProtocolError("malformed JSON");
    if (!message.is_object()) throw ProtocolError("a message must be a JSON object");
    const std::string type = string_field(message, "type", {});
    if (type == "ack") {
        return Ack{static_cast<std::uint32_t>(integer_field(
            message, "frame", 0, std::numeric_limits<std::uint32_t>::max(), {"ack"}))};
    }
    if (type == "input") return parse_input(message, width, height);
    if (type == "command") return parse_command(message);
    if (type == "set") return parse_set(message);
    if (type == "view") return parse_view(message);
    throw ProtocolError("unknown message type \"" + type +
                        "\" (allowed: ack input command set view)");
}

std::string error_message(const std::string& message) {
    nlohmann::ordered_json out; // "type" first
    out["type"] = "error";
    out["message"] = message;
    return out.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string ack_message(std::uint32_t frame) {
    return "{\"type\":\"ack\",\"frame\":" + std::to_string(frame) + "}";
}

std::string input_message(const InputBatch& batch) {
    using Kind = render::InputEvent::Kind;
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const render::InputEvent& event : batch.events) {
        nlohmann::ordered_json out;
        switch (event.kind) {
        case Kind::move:
        case Kind::down:
        case Kind::up:
        case Kind::wheel:
            out["e"] = event.kind == Kind::move   ? "move"
                       : event.kind == Kind::down ? "down"
                       : event.kind == Kind::up   ? "up"
                                                  : "wheel";
            out["x"] = event.x;
            out["y"] = event.y;
            if (event.kind == Kind::down || event.kind == Kind::up) out["b"] = event.button;
            if (event.kind == Kind::wheel) out["dy"] = event.wheel;
            out["m"] = event.modifiers;
            break;
        case Kind::key:
            out["e"] = "key";
            out["k"] = static_cast<int>(event.key);
            out["d"] = event.key_down;
            out["m"] = event.modifiers;
            break;
        case Kind::character:
            out["e"] = "char";
            out["c"] = event.codepoint;
            break;
        }
        events.push_back(std::move(out));
    }
    nlohmann::ordered_json message;
    message["type"] = "input";
    message["seq"] = batch.seq;
    message["events"] = std::move(events);
    return message.dump();
}

std::string_view content_type_for(std::string_view file_name) {
    const auto dot = file_name.rfind('.');
    const std::string_view extension = dot == std::string_view::npos ? "" : file_name.substr(dot);
    if (extension == ".mp4") return "video/mp4";
    if (extension == ".csv") return "text/csv; charset=utf-8";
    if (extension == ".json") return "application/json";
    if (extension == ".jsonl") return "application/x-ndjson";
    if (extension == ".vtp" || extension == ".vtu" || extension == ".pvd") return "application/xml";
    if (extension == ".png") return "image/png";
    if (extension == ".txt") return "text/plain; charset=utf-8";
    return "application/octet-stream";
}

} // namespace hmps::serve
