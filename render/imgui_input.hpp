// Feeds forwarded input events into Dear ImGui. Debian 12's ImGui 1.86 has the state API
// (io.MousePos, io.MouseDown[], io.KeysDown[], ...): ImGui compares the state of one frame with
// the last, so a press and its release set within one frame would never be seen. This adapter
// therefore feeds at most one transition per button or key per frame and keeps the rest for the
// next frame (SERVE.md §4.5 rule 2). ImGui 1.87 and later queue events themselves and trickle
// them the same way; there the adapter forwards every event (AddMousePosEvent and friends).
#pragma once

#include "input_event.hpp"

#include <deque>

struct ImGuiIO;

namespace hmps::render {

class ImguiInput {
  public:
    // Queues an event (frame thread).
    void push(const InputEvent& event);
    // Feeds the queue into io (the current context's, before its NewFrame): moves always,
    // at most one transition per mouse button or key; it stops at the second transition of the
    // same button or key (and at a move or a modifier change after a button transition, so the
    // press is seen where it happened) and keeps the rest for the next frame.
    void feed(ImGuiIO& io);
    // Events left: draw another frame even without a new snapshot.
    bool pending() const { return !queue_.empty(); }

  private:
    std::deque<InputEvent> queue_;
};

} // namespace hmps::render
