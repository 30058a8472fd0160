#include "colour_range.hpp"

#include <algorithm>
#include <cmath>

namespace hmps::render {

ValueRange finite_extremes(std::span<const double> values) {
    ValueRange range;
    bool first = true;
    for (const double v : values) {
        if (!std::isfinite(v)) continue;
        range.lo = first ? v : std::min(range.lo, v);
        range.hi = first ? v : std::max(range.hi, v);
        first = false;
    }
    return range;
}

ValueRange WideningRange::update(Field field, double time, std::span<const double> values) {
    const ValueRange frame = finite_extremes(values);
    if (!started_ || field != field_ || time < time_) {
        range_ = frame;
    } else {
        range_.lo = std::min(range_.lo, frame.lo);
        range_.hi = std::max(range_.hi, frame.hi);
    }
    started_ = true;
    field_ = field;
    time_ = time;
    return range_;
}

} // namespace hmps::render
