// Names, units and number formatting for the text drawn over a frame. Results are short
// fixed-size strings on the stack: text drawn every frame allocates nothing.
#pragma once

#include "engine/fields.hpp"

namespace hmps::render {

struct FieldDescription {
    const char* name; // "Vertical displacement"
    const char* unit; // SI, without prefix: "m"
};
FieldDescription describe(Field field);

struct ShortText {
    char chars[48] = {};
    const char* c_str() const { return chars; }
};

// The SI prefix (n .. G) that puts the largest magnitude in [1, 1000), and the factor that
// converts values into the prefixed unit: ("m", 1000) for 0.05 m.
struct ScaledUnit {
    const char* prefix = "";
    double factor = 1.0;
};
ScaledUnit scaled_unit(double largest_magnitude);

// Three significant digits: "12.3", "0", "-4.5e+03".
ShortText format_number(double value);

// Values spread over a range, all with the decimals that resolve the range to about three
// digits: 0 .. 20.6 gives "0.0", "10.3", "20.6" (not "0.000259" for a value of almost zero).
ShortText format_in_range(double value, double range);

// A value with its own prefixed unit: "1.23 kJ".
ShortText format_quantity(double value, const char* unit);

} // namespace hmps::render
