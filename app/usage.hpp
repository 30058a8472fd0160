// The help texts: `hmps --help` and `hmps COMMAND --help`.
#pragma once

#include <string>

namespace hmps {

std::string usage_text();
// For "run", "render", "record" and "snapshot".
std::string command_usage_text(const std::string& command);

} // namespace hmps
