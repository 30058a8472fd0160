// printf-style formatting of one number, shared by messages and output files.
#pragma once

#include <string>

namespace hmps {

// "%g" for messages; outputs pass their own precision ("%.10g", "%.17g").
std::string format_number(double value, const char* format = "%g");

} // namespace hmps
