#include "quantity_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace hmps::render {

FieldDescription describe(Field field) {
    switch (field) {
    case Field::displacement:
        return {"Displacement", "m"};
    case Field::vertical_displacement:
        return {"Vertical displacement", "m"};
    case Field::membrane_energy_density:
        return {"Membrane energy density", "J/m\u00b2"};
    case Field::bending_energy_density:
        return {"Bending energy density", "J/m\u00b2"};
    case Field::von_mises:
        return {"Von Mises stress", "Pa"};
    case Field::director_angle:
        return {"Director angle", "rad"};
    }
    return {"Field", ""};
}

ScaledUnit scaled_unit(double largest_magnitude) {
    static constexpr const char* prefixes[] = {"n", "\u00b5", "m", "", "k", "M", "G"};
    if (!(largest_magnitude > 0) || !std::isfinite(largest_magnitude)) return {};
    const int thousands =
        std::clamp(static_cast<int>(std::floor(std::log10(largest_magnitude) / 3.0)), -3, 3);
    return {prefixes[thousands + 3], std::pow(1000.0, -thousands)};
}

ShortText format_number(double value) {
    ShortText text;
    std::snprintf(text.chars, sizeof text.chars, "%.3g", value == 0.0 ? 0.0 : value); // no "-0"
    return text;
}

ShortText format_in_range(double value, double range) {
    if (!(range > 0) || !std::isfinite(range)) return format_number(value);
    const int decimals = std::clamp(2 - static_cast<int>(std::floor(std::log10(range))), 0, 9);
    ShortText text;
    std::snprintf(text.chars, sizeof text.chars, "%.*f", decimals, value);
    if (std::string_view(text.chars).find_first_not_of("-0.") == std::string_view::npos)
        std::snprintf(text.chars, sizeof text.chars, "%.*f", decimals, 0.0); // no "-0.0"
    return text;
}

ShortText format_quantity(double value, const char* unit) {
    const ScaledUnit scaled = scaled_unit(std::fabs(value));
    ShortText text;
    std::snprintf(text.chars, sizeof text.chars, "%s %s%s",
                  format_number(value * scaled.factor).c_str(), scaled.prefix, unit);
    return text;
}

} // namespace hmps::render
