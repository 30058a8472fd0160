// The colour map's automatic range over a sequence of frames. Rescaled to every frame's own
// extremes, a movie's colours flicker: the same colour means another value from one frame to
// the next, and a shell at rest between two swings lights up in full colour. So the range of a
// sequence only widens: it spans every value drawn since the sequence began. A sequence begins
// with the first frame, and again when the field changes or the simulated time goes back (a
// reset, or another run drawn by the same renderer).
#pragma once

#include "engine/fields.hpp"

#include <span>

namespace hmps::render {

struct ValueRange {
    double lo = 0.0, hi = 0.0; // lo == hi when every value is the same (or none is finite)
};

// The extremes of the finite values (0, 0 when none is).
ValueRange finite_extremes(std::span<const double> values);

class WideningRange {
  public:
    // This frame's finite extremes merged into the sequence's range (which it returns), or a
    // new sequence started from them.
    ValueRange update(Field field, double time, std::span<const double> values);
    // The next update() begins a new sequence.
    void restart() { started_ = false; }

  private:
    bool started_ = false;
    Field field_ = Field::displacement;
    double time_ = 0.0;
    ValueRange range_;
};

} // namespace hmps::render
