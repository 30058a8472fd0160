// The WebSocket messages of `hmps serve` (SERVE.md §4.3): the 32-byte frame header, and every
// way parse_client_message refuses a client's text.
#include "app/serve_protocol.hpp"

#include <catch2/catch.hpp>

using namespace hmps;
using namespace hmps::serve;

namespace {

constexpr int width = 640, height = 360;

ClientMessage parse(const std::string& text) {
    return parse_client_message(text, width, height);
}

// The text of the ProtocolError a message gets ("" when it is accepted).
std::string refusal(const std::string& text) {
    try {
        parse(text);
    } catch (const ProtocolError& error) {
        return error.what();
    }
    return "";
}

std::string input_with(const std::string& event) {
    return R"({"type":"input","seq":1,"events":[)" + event + "]}";
}

} // namespace

TEST_CASE("a frame header survives encoding, little-endian at the documented offsets",
          "[serve][protocol]") {
    FrameHeader header;
    header.frame = 0x01020304;
    header.width = 1280;
    header.height = 720;
    header.input_seq = 4000000000u;
    header.flags = frame_still | frame_paused;
    header.time = 0.1 + 0.2; // bits that a float round trip would change
    const std::string jpeg = "\xFF\xD8 jpeg bytes \xFF\xD9";
    const std::string message = encode_frame(header, jpeg);
    REQUIRE(message.size() == frame_header_bytes + jpeg.size());
    // "HMPF" spelled by the bytes, version 1, header length 32, frame number LSB first.
    CHECK(message.substr(0, 4) == "HMPF");
    CHECK(message[4] == 1);
    CHECK(message[5] == 0);
    CHECK(message[6] == 32);
    CHECK(message[8] == 0x04);
    CHECK(message[11] == 0x01);
    CHECK(static_cast<unsigned char>(message[12]) == (1280 & 0xFF));
    CHECK(message.substr(frame_header_bytes) == jpeg);

    const auto decoded = decode_frame_header(message);
    REQUIRE(decoded);
    CHECK(decoded->frame == header.frame);
    CHECK(decoded->width == header.width);
    CHECK(decoded->height == header.height);
    CHECK(decoded->input_seq == header.input_seq);
    CHECK(decoded->flags == header.flags);
    CHECK(decoded->time == header.time); // bit for bit
}

TEST_CASE("decode_frame_header refuses what is not a frame", "[serve][protocol]") {
    const std::string frame = encode_frame({}, "jpeg");
    CHECK_FALSE(decode_frame_header(frame.substr(0, 31)));
    std::string wrong_magic = frame;
    wrong_magic[0] = 'X';
    CHECK_FALSE(decode_frame_header(wrong_magic));
    std::string wrong_version = frame;
    wrong_version[4] = 2;
    CHECK_FALSE(decode_frame_header(wrong_version));
    std::string short_header = frame;
    short_header[6] = 16;
    CHECK_FALSE(decode_frame_header(short_header));
    std::string long_header = frame;
    long_header[6] = 100; // beyond the 36-byte message
    CHECK_FALSE(decode_frame_header(long_header));
    // A longer header (a later version's extra fields) is skipped by its length.
    std::string longer = frame;
    longer[6] = 36;
    CHECK(decode_frame_header(longer));
}

TEST_CASE("every client message type parses into its typed form", "[serve][protocol]") {
    CHECK(std::get<Ack>(parse(R"({"type":"ack","frame":4294967295})")).frame == 4294967295u);

    const auto batch = std::get<InputBatch>(
        parse(R"({"type":"input","seq":7,"events":[{"e":"move","x":0,"y":360,"m":1},)"
              R"({"e":"down","x":10.5,"y":20,"b":2,"m":3},{"e":"up","x":640,"y":0,"b":0},)"
              R"({"e":"wheel","x":1,"y":2,"dy":-3.5,"m":0},{"e":"key","k":21,"d":true,"m":2},)"
              R"({"e":"char","c":8364}]})"));
    CHECK(batch.seq == 7);
    REQUIRE(batch.events.size() == 6);
    using Kind = render::InputEvent::Kind;
    CHECK(batch.events[0].kind == Kind::move);
    CHECK(batch.events[0].y == 360); // the edge counts as inside
    CHECK(batch.events[0].modifiers == render::shift);
    CHECK(batch.events[1].kind == Kind::down);
    CHECK(batch.events[1].x == 10.5);
    CHECK(batch.events[1].button == 2);
    CHECK(batch.events[1].modifiers == (render::shift | render::ctrl));
    CHECK(batch.events[2].kind == Kind::up);
    CHECK(batch.events[2].modifiers == 0); // "m" left out: no modifiers
    CHECK(batch.events[3].kind == Kind::wheel);
    CHECK(batch.events[3].wheel == -3.5);
    CHECK(batch.events[4].kind == Kind::key);
    CHECK(batch.events[4].key == render::Key::z);
    CHECK(batch.events[4].key_down);
    CHECK(batch.events[5].kind == Kind::character);
    CHECK(batch.events[5].codepoint == 8364u);

    const auto step = std::get<Command>(parse(R"({"type":"command","name":"step","count":10})"));
    CHECK(step.name == "step");
    CHECK(step.count == 10);
    CHECK(std::get<Command>(parse(R"({"type":"command","name":"take_control"})")).count == 1);
    const auto set = std::get<SetParameter>(
        parse(R"({"type":"set","key":"damping.mass","value":"1.5","extra":0})"));
    CHECK(set.key == "damping.mass");
    CHECK(set.value == "1.5");
    const auto view = std::get<ViewPreferences>(
        parse(R"({"type":"view","quality":95,"max_fps":1,"in_flight":4})"));
    CHECK(view.quality == 95);
    CHECK(view.max_fps == 1);
    CHECK(view.in_flight == 4);
}

TEST_CASE("input_message and ack_message give what parse_client_message reads back",
          "[serve][protocol]") {
    InputBatch batch;
    batch.seq = 42;
    render::InputEvent move;
    move.x = 12.25;
    move.y = 7;
    move.modifiers = render::alt;
    render::InputEvent key;
    key.kind = render::InputEvent::Kind::key;
    key.key = render::Key::escape;
    key.key_down = true;
    render::InputEvent character;
    character.kind = render::InputEvent::Kind::character;
    character.codepoint = 'q';
    batch.events = {move, key, character};
    const std::string text = input_message(batch);
    CHECK(text.rfind(R"({"type":"input")", 0) == 0);
    const auto back = std::get<InputBatch>(parse(text));
    CHECK(back.seq == 42);
    REQUIRE(back.events.size() == 3);
    CHECK(back.events[0].x == 12.25);
    CHECK(back.events[0].modifiers == render::alt);
    CHECK(back.events[1].key == render::Key::escape);
    CHECK(back.events[2].codepoint == 'q');
    CHECK(std::get<Ack>(parse(ack_message(9))).frame == 9);
    CHECK(error_message("a \"quoted\" reason") ==
          R"({"type":"error","message":"a \"quoted\" reason"})");
}

TEST_CASE("parse_client_message refuses malformed and unknown messages with one line",
          "[serve][protocol]") {
    CHECK(refusal("{\"type\":") == "malformed JSON");
    CHECK(refusal("") == "malformed JSON");
    CHECK(refusal("[1,2]") == "a message must be a JSON object");
    CHECK(refusal(R"({"frame":1})") == R"(missing field "type")");
    CHECK(refusal(R"({"type":3})") == R"("type" must be a string)");
    CHECK(refusal(R"({"type":"hello"})") ==
          R"(unknown message type "hello" (allowed: ack input command set view))");
    CHECK(refusal(std::string(max_client_message_bytes + 1, ' ')).find("at most 65536") !=
          std::string::npos);
    for (const std::string& text :
         {refusal("{\"type\":"), refusal(R"({"type":"input","seq":1,"events":[{"e":"move"}]})")})
        CHECK(text.find('\n') == std::string::npos);
}

TEST_CASE("parse_client_message refuses missing and wrong-typed fields", "[serve][protocol]") {
    CHECK(refusal(R"({"type":"ack"})") == R"(ack: missing field "frame")");
    CHECK(refusal(R"({"type":"ack","frame":"1"})") == R"(ack: "frame" must be an integer)");
    CHECK(refusal(R"({"type":"ack","frame":1.5})") == R"(ack: "frame" must be an integer)");
    CHECK(refusal(R"({"type":"ack","frame":-1})") == R"(ack: "frame" -1 is outside 0..4294967295)");
    CHECK(refusal(R"({"type":"ack","frame":4294967296})") ==
          R"(ack: "frame" 4294967296 is outside 0..4294967295)");
    CHECK(refusal(R"({"type":"input","events":[]})") == R"(input: missing field "seq")");
    CHECK(refusal(R"({"type":"input","seq":1})") == R"(input: missing field "events")");
    CHECK(refusal(R"({"type":"input","seq":1,"events":{}})") ==
          R"(input: "events" must be an array)");
    CHECK(refusal(input_with("3")) == "input event 0: must be an object");
    CHECK(refusal(input_with(R"({"x":1,"y":1})")) == R"(input event 0: missing field "e")");
    CHECK(refusal(input_with(R"({"e":"move","x":1})")) == R"(input event 0: missing field "y")");
    CHECK(refusal(input_with(R"({"e":"move","x":"1","y":1})")) ==
          R"(input event 0: "x" must be a number)");
    CHECK(refusal(input_with(R"({"e":"move","x":1,"y":1,"m":"shift"})")) ==
          R"(input event 0: "m" must be an integer)");
    CHECK(refusal(input_with(R"({"e":"down","x":1,"y":1})")) ==
          R"(input event 0: missing field "b")");
    CHECK(refusal(input_with(R"({"e":"wheel","x":1,"y":1})")) ==
          R"(input event 0: missing field "dy")");
    CHECK(refusal(input_with(R"({"e":"key","k":1,"d":1})")) ==
          R"(input event 0: "d" must be true or false)");
    CHECK(refusal(input_with(R"({"e":"char"})")) == R"(input event 0: missing field "c")");
    CHECK(refusal(R"({"type":"command"})") == R"(command: missing field "name")");
    CHECK(refusal(R"({"type":"command","name":"step","count":"2"})") ==
          R"(command: "count" must be an integer)");
    CHECK(refusal(R"({"type":"set","value":"1"})") == R"(set: missing field "key")");
    CHECK(refusal(R"({"type":"set","key":"damping.mass","value":1.5})") ==
          R"(set: "value" must be a string)");
    CHECK(refusal(R"({"type":"set","key":"","value":"1"})") == R"(set: "key" is empty)");
    CHECK(refusal(R"({"type":"view","quality":80,"max_fps":30})") ==
          R"(view: missing field "in_flight")");
}

TEST_CASE("parse_client_message refuses unknown events and commands, naming the allowed ones",
          "[serve][protocol]") {
    CHECK(refusal(input_with(R"({"e":"click","x":1,"y":1})")) ==
          R"(input event 0: unknown event "click" (allowed: move down up wheel key char))");
    CHECK(refusal(R"({"type":"command","name":"quit"})") ==
          R"(command: unknown command "quit" (allowed: pause resume step reset record_start )"
          R"(record_stop save_outputs save_vtk reset_view take_control))");
}

TEST_CASE("parse_client_message refuses non-finite numbers and coordinates outside the frame",
          "[serve][protocol]") {
    // JSON has no NaN or infinity literals; a number beyond the double range would become one.
    CHECK(refusal(input_with(R"({"e":"move","x":1e999,"y":1})")) == "malformed JSON");
    CHECK(refusal(input_with(R"({"e":"wheel","x":1,"y":1,"dy":-1e400})")) == "malformed JSON");
    CHECK(refusal(input_with(R"({"e":"move","x":NaN,"y":1})")) == "malformed JSON");
    CHECK(refusal(input_with(R"({"e":"move","x":Infinity,"y":1})")) == "malformed JSON");
    CHECK(refusal(input_with(R"({"e":"move","x":-0.5,"y":1})")).find("\"x\" -0.5") !=
          std::string::npos);
    CHECK(refusal(input_with(R"({"e":"move","x":640.5,"y":1})")) ==
          R"(input event 0: "x" 640.5 is outside the frame 0..640)");
    CHECK(refusal(input_with(R"({"e":"down","x":1,"y":361,"b":0})")) ==
          R"(input event 0: "y" 361 is outside the frame 0..360)");
    // The second event is the one named.
    CHECK(refusal(input_with(R"({"e":"move","x":1,"y":1},{"e":"move","x":1,"y":-1})"))
              .rfind("input event 1:", 0) == 0);
}

TEST_CASE("parse_client_message refuses more than 256 events and out-of-range values",
          "[serve][protocol]") {
    const std::string move = R"({"e":"move","x":1,"y":1})";
    std::string events = move;
    for (int i = 1; i < 256; ++i)
        events += "," + move;
    CHECK(std::get<InputBatch>(parse(input_with(events))).events.size() == 256);
    CHECK(refusal(input_with(events + "," + move)) ==
          "input: 257 events, at most 256 in one message");

    CHECK(refusal(input_with(R"({"e":"down","x":1,"y":1,"b":3})")) ==
          R"(input event 0: "b" 3 is outside 0..2)");
    CHECK(refusal(input_with(R"({"e":"move","x":1,"y":1,"m":16})")) ==
          R"(input event 0: "m" 16 is outside 0..15)");
    CHECK(refusal(input_with(R"({"e":"key","k":22,"d":true})")) ==
          R"(input event 0: "k" 22 is outside 0..21)");
    CHECK(refusal(input_with(R"({"e":"key","k":-1,"d":true})")) ==
          R"(input event 0: "k" -1 is outside 0..21)");
    CHECK(refusal(input_with(R"({"e":"char","c":0})")) ==
          R"(input event 0: "c" 0 is outside 1..1114111)");
    CHECK(refusal(input_with(R"({"e":"char","c":1114112})")) ==
          R"(input event 0: "c" 1114112 is outside 1..1114111)");
    CHECK(refusal(input_with(R"({"e":"char","c":55296})")) ==
          R"(input event 0: "c" 55296 is a UTF-16 surrogate)");
    CHECK(refusal(R"({"type":"input","seq":4294967296,"events":[]})") ==
          R"(input: "seq" 4294967296 is outside 0..4294967295)");
    CHECK(refusal(R"({"type":"command","name":"step","count":0})") ==
          R"(command: "count" 0 is outside 1..1000000)");
    CHECK(refusal(R"({"type":"command","name":"step","count":1000001})") ==
          R"(command: "count" 1000001 is outside 1..1000000)");
    CHECK(refusal(R"({"type":"view","quality":49,"max_fps":30,"in_flight":2})") ==
          R"(view: "quality" 49 is outside 50..95)");
    CHECK(refusal(R"({"type":"view","quality":96,"max_fps":30,"in_flight":2})") ==
          R"(view: "quality" 96 is outside 50..95)");
    CHECK(refusal(R"({"type":"view","quality":80,"max_fps":0,"in_flight":2})") ==
          R"(view: "max_fps" 0 is outside 1..60)");
    CHECK(refusal(R"({"type":"view","quality":80,"max_fps":61,"in_flight":2})") ==
          R"(view: "max_fps" 61 is outside 1..60)");
    CHECK(refusal(R"({"type":"view","quality":80,"max_fps":30,"in_flight":0})") ==
          R"(view: "in_flight" 0 is outside 1..4)");
    CHECK(refusal(R"({"type":"view","quality":80,"max_fps":30,"in_flight":5})") ==
          R"(view: "in_flight" 5 is outside 1..4)");
}

TEST_CASE("downloads get a Content-Type by their extension", "[serve][protocol]") {
    CHECK(content_type_for("recording-001.mp4") == "video/mp4");
    CHECK(content_type_for("summary.json") == "application/json");
    CHECK(content_type_for("timeseries.csv") == "text/csv; charset=utf-8");
    CHECK(content_type_for("state.vtp") == "application/xml");
    CHECK(content_type_for("no_extension") == "application/octet-stream");
}
