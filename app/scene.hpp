// A scene file (TOML) read into plain, validated values. Every accepted key is declared in
// parameters.cpp; load_scene() rejects anything else with a one-line InputError of the form
// "FILE:LINE:COL: KEY: what is wrong; allowed: ...".
#pragma once

#include "engine/geometry.hpp"
#include "engine/initial.hpp"
#include "engine/model.hpp"

#include "render/renderer.hpp"

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hmps {

struct ConstraintSpec {
    Support support = Support::clamp;
    std::optional<Edge> edge; // exactly one of edge and box
    std::optional<Box> box;   // z bounds span all z
    std::string label;        // "constraint[1]", for messages
    std::string location;     // "FILE:LINE:COL" of the entry, for checks made after reading
};

struct ProbeSpec {
    std::string name;
    double at[2] = {0, 0}; // reference coordinates (m)
};

struct RestStart {};
struct CantileverModeStart {
    double tip_velocity = 0.0; // m/s
};
struct UniformStart {
    double velocity[3] = {0, 0, 0}; // m/s
};
struct SpinStart {
    double rate = 0.0;            // rad/s
    double axis[3] = {0, 0, 1};   // unit
    double center[3] = {0, 0, 0}; // m
};
using InitialCondition =
    std::variant<RestStart, CantileverModeStart, UniformStart, SpinStart, RandomPerturbation>;

// [render] and [camera]: how frames look and at which simulated times they are taken.
struct RenderSettings {
    int width = 1280, height = 720; // px
    double fps = 30.0;              // frames per second of movie time
    double time_scale = 1.0;        // simulated seconds per second of movie time
    int png_compression = 1;        // zlib level, 0..9
    render::DrawOptions draw;
    render::Camera camera;
};

struct Scene {
    std::string file; // the scene file as given
    std::string name;
    double duration = 0.0; // s

    double size[2] = {0, 0}; // m
    double spacing = 0.0;    // requested (m)
    double thickness = 0.0;  // m
    Material material;

    Rotations rotations = Rotations::small;
    double theta_max = 0.0; // rad
    bool rotary_inertia_scaling = false;

    double safety = 0.0;        // fraction of the stable step
    double energy_growth = 0.0; // fraction of the initial total energy
    int check_interval = 1;     // steps
    double output_interval = 0; // s; 0 = automatic

    std::vector<ConstraintSpec> constraints; // in file order: later entries win
    InitialCondition initial;
    std::vector<ProbeSpec> probes;
    RenderSettings render;
};

// overrides: "key.path=value" strings from --set, applied before validation. Paths may index
// arrays of tables ("constraint[0].type"); index == current length appends an entry.
// Throws InputError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

} // namespace hmps
