// The two ways a run ends early, each carrying one line for the user.
#pragma once

#include <stdexcept>
#include <string>

namespace hmps {

// Bad input: scene file, --set override, command-line flag or output directory (exit code 2).
class InputError : public std::runtime_error {
  public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// The simulation became untrustworthy while running (exit code 3).
class NumericalFailure : public std::runtime_error {
  public:
    explicit NumericalFailure(const std::string& message) : std::runtime_error(message) {}
};

} // namespace hmps
