// Which scene keys the page may change (`set` messages and the controls panel), and the
// sliders the panel shows. The allowlist never lets a client name a file or change the frame
// size: only keys that take effect in a running session (display, live, rebuild-keep-state)
// plus the panel's own restart keys, each validated by the scene reader as `--set` is.
#pragma once

#include "serve_messages.hpp"

#include <string>
#include <vector>

namespace hmps {
class Session;
}

namespace hmps::serve {

// "" when the page may set the key, else the one-line reason with what is allowed.
std::string refusal(const Session& session, const std::string& key);

// The panel's sliders for this session's scene, with their current values: material,
// thickness, damping and, when the scene has a gravity load, its magnitude.
std::vector<ParameterInfo> panel_parameters(const Session& session);

// The number a slider shows for a value text of its key: the text itself, or for the
// gravity slider the magnitude along -z of the vector "[x, y, z]".
double slider_value(const ParameterInfo& slider, const std::string& value);

} // namespace hmps::serve
