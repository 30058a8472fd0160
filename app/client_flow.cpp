#include "app/client_flow.hpp"

#include <algorithm>
#include <stdexcept>

namespace hmps::serve {

ClientFlow::ClientFlow(int in_flight_limit, std::size_t text_limit)
    : in_flight_limit_(default_in_flight), text_limit_(text_limit) {
    set_in_flight_limit(in_flight_limit);
}

void ClientFlow::set_in_flight_limit(int limit) {
    if (limit < 1 || limit > max_in_flight)
        throw std::invalid_argument("in_flight must be 1.." + std::to_string(max_in_flight));
    in_flight_limit_ = limit;
}

void ClientFlow::offer_frame(std::shared_ptr<const std::string> frame, std::uint32_t number) {
    pending_frame_ = std::move(frame);
    pending_number_ = number;
}

bool ClientFlow::offer_text(std::string text, bool is_status) {
    auto data = std::make_shared<const std::string>(std::move(text));
    if (is_status) {
        const auto waiting = std::find_if(texts_.begin(), texts_.end(),
                                          [](const Text& queued) { return queued.is_status; });
        if (waiting != texts_.end()) {
            waiting->data = std::move(data);
            return true;
        }
    }
    if (texts_.size() >= text_limit_) return false;
    texts_.push_back({std::move(data), is_status});
    return true;
}

void ClientFlow::acknowledge(std::uint32_t frame) {
    // Frame numbers are sent in increasing order, so the acknowledged ones are a prefix.
    while (!in_flight_.empty() && in_flight_.front() <= frame)
        in_flight_.pop_front();
}

bool ClientFlow::can_take_frame() const {
    return frames_in_flight() + (pending_frame_ ? 1 : 0) < in_flight_limit_;
}

ClientFlow::Outgoing ClientFlow::next() {
    if (writing_) return {};
    if (!texts_.empty()) {
        Outgoing out{std::move(texts_.front().data), false, 0};
        texts_.pop_front();
        writing_ = true;
        return out;
    }
    if (pending_frame_ && frames_in_flight() < in_flight_limit_) {
        Outgoing out{std::move(pending_frame_), true, pending_number_};
        pending_frame_.reset();
        in_flight_.push_back(out.frame);
        writing_ = true;
        return out;
    }
    return {};
}

void ClientFlow::write_done() {
    writing_ = false;
}

} // namespace hmps::serve
