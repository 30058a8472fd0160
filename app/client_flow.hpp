// Flow control of one WebSocket client (SERVE.md §4.9), without any I/O so that it can be
// tested alone: at most `in_flight` frames sent and not yet acknowledged, one slot for the
// newest unsent frame (a newer one replaces it: slow clients skip frames, the server never
// queues them), a bounded text queue in which a newer status replaces an unsent one, and one
// write at a time. The server asks next() for what to write whenever no write is running.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace hmps::serve {

class ClientFlow {
  public:
    static constexpr int default_in_flight = 2;
    static constexpr int max_in_flight = 4;
    static constexpr std::size_t default_text_limit = 64;

    explicit ClientFlow(int in_flight_limit = default_in_flight,
                        std::size_t text_limit = default_text_limit);

    // 1..max_in_flight (a ViewPreferences message); frames already in flight stay in flight.
    void set_in_flight_limit(int limit);
    int in_flight_limit() const { return in_flight_limit_; }

    // The newest frame (encode_frame() bytes, frame number increasing): replaces an unsent one.
    void offer_frame(std::shared_ptr<const std::string> frame, std::uint32_t number);
    // Queues a text message; a status replaces an unsent status (in its place in the queue).
    // False when the queue is full (the client reads nothing: the server closes it).
    bool offer_text(std::string text, bool is_status);

    // The client drew `frame`: it and every older frame in flight are free.
    void acknowledge(std::uint32_t frame);

    // Frames in flight plus the unsent one are below the limit: a new frame would go out.
    bool can_take_frame() const;

    struct Outgoing {
        std::shared_ptr<const std::string> data; // nullptr: nothing to write now
        bool binary = false;
        std::uint32_t frame = 0; // binary: the frame number
    };
    // The next message to write (texts before frames; a frame only while fewer than the limit
    // are in flight), or data == nullptr. Marks the write running (and the frame in flight)
    // until write_done().
    Outgoing next();
    void write_done();
    bool writing() const { return writing_; }

    int frames_in_flight() const { return static_cast<int>(in_flight_.size()); }
    bool frame_waiting() const { return pending_frame_ != nullptr; }
    std::size_t texts_waiting() const { return texts_.size(); }

  private:
    struct Text {
        std::shared_ptr<const std::string> data;
        bool is_status = false;
    };
    int in_flight_limit_;
    std::size_t text_limit_;
    std::deque<std::uint32_t> in_flight_; // frame numbers sent (or being sent), not acknowledged
    std::shared_ptr<const std::string> pending_frame_;
    std::uint32_t pending_number_ = 0;
    std::deque<Text> texts_;
    bool writing_ = false;
};

} // namespace hmps::serve
