// Where drawn frames go: a directory of PNG files or a movie. Called on the encoder thread,
// one frame at a time in frame order.
#pragma once

#include "render/image.hpp"

namespace hmps {

class FrameSink {
  public:
    virtual ~FrameSink() = default;
    virtual void write(const render::Image& frame) = 0;
    // After the last frame: completes the output (a movie is closed and renamed into place).
    virtual void finish() = 0;
};

} // namespace hmps
