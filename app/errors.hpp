// The three ways a run ends early, each carrying one line for the user.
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

// SIGINT or SIGTERM asked the run to stop (interrupt.hpp): the outputs are completed up to the
// state reached, and the exit code is 128 + the signal.
class Interrupted : public std::runtime_error {
  public:
    explicit Interrupted(const std::string& message) : std::runtime_error(message) {}
};

} // namespace hmps
