#include "number_format.hpp"

#include <cstdio>

namespace hmps {

std::string format_number(double value, const char* format) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

} // namespace hmps
