#include "serve_keys.hpp"

#include "number_format.hpp"
#include "parameters.hpp"
#include "session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace hmps::serve {
namespace {

// Keys that would change the stream (its frame size) or name something outside the run.
constexpr const char* fixed_keys[] = {"render.width", "render.height", "render.fps",
                                      "render.png_compression", "scene.name"};

// The panel's restart keys: allowed from the page, they ask for a reset in the panel.
constexpr const char* panel_restart_keys[] = {"shell.thickness"};

struct Slider {
    const char* key;
    const char* label;
    double min, max; // the slider's span; typed values may go beyond within the key's limits
    bool logarithmic;
};

// Damping first: at 640x360 the panel shows only its first few sliders without scrolling.
constexpr Slider damping_sliders[] = {
    {"damping.mass", "mass damping", 0.0, 20.0, false},
    {"damping.strain_rate", "strain-rate damping", 0.0, 0.1, false},
};
constexpr Slider material_sliders[] = {
    {"material.young", "Young's modulus E", 1.0e3, 1.0e12, true},
    {"material.poisson", "Poisson's ratio nu", 0.0, 0.49, false},
    {"material.density", "density rho", 1.0, 2.0e4, true},
    {"shell.thickness", "thickness h", 1.0e-4, 10.0, true},
};

double number_value(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    return end != text.c_str() ? value : 0.0;
}

// Spans around typical values; the scene's own value widens them.
ParameterInfo slider_info(const Session& session, const Slider& slider) {
    const KeySpec& spec = key_spec(scene_key_table(), slider.key);
    ParameterInfo info;
    info.key = slider.key;
    info.label = slider.label;
    info.unit = std::string(spec.unit);
    info.value = number_value(session.get(slider.key));
    info.min = std::min(slider.min, info.value);
    info.max = std::max(slider.max, info.value);
    info.logarithmic = slider.logarithmic;
    info.effect = std::string(slider.key) == "shell.thickness"
                      ? "restart"
                      : std::string(effect_name(session.effect_of(slider.key)));
    return info;
}

} // namespace

std::string refusal(const Session& session, const std::string& key) {
    const std::string allowed =
        "allowed from the page: render.*, camera.* (but not the frame size or rate), the live "
        "and rebuild-keep-state keys of `hmps keys --help`, and shell.thickness";
    for (const char* fixed : fixed_keys)
        if (key == fixed) return key + ": fixed while serving; " + allowed;
    for (const char* restart : panel_restart_keys)
        if (key == restart) return "";
    Effect effect;
    try {
        effect = session.effect_of(key);
    } catch (const std::exception& error) {
        return error.what();
    }
    if (effect == Effect::restart) return key + ": a restart key; " + allowed;
    return "";
}

std::vector<ParameterInfo> panel_parameters(const Session& session) {
    std::vector<ParameterInfo> parameters;
    if (session.solid()) return parameters;
    for (const Slider& slider : damping_sliders)
        parameters.push_back(slider_info(session, slider));
    // Gravity as a magnitude g along -z of the scene's first gravity load (x and y kept).
    const auto& loads = session.scene().loads;
    const auto gravity = std::find_if(loads.begin(), loads.end(), [](const LoadEntry& load) {
        return load.type == LoadKind::gravity;
    });
    if (gravity != loads.end()) {
        ParameterInfo info;
        info.key = "load[" + std::to_string(gravity - loads.begin()) + "].acceleration";
        info.label = "gravity g (along -z)";
        info.unit = "m/s^2";
        info.value = -gravity->vector[2];
        info.min = std::min(0.0, info.value);
        info.max = std::max(30.0, info.value);
        info.effect = "live";
        info.value_format = "[" + format_number(gravity->vector[0], "%.17g") + ", " +
                            format_number(gravity->vector[1], "%.17g") + ", -%.6g]";
        parameters.push_back(info);
    }
    for (const Slider& slider : material_sliders)
        parameters.push_back(slider_info(session, slider));
    return parameters;
}

double slider_value(const ParameterInfo& slider, const std::string& value) {
    if (slider.key.ends_with(".acceleration"))
        return -number_value(value.substr(value.rfind(',') + 1));
    return number_value(value);
}

} // namespace hmps::serve
