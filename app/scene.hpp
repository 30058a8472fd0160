// A scene file (TOML) read into plain, validated values. Every accepted key is declared in
// parameters.cpp; load_scene() rejects anything else with a one-line InputError of the form
// "FILE:LINE:COL: KEY: what is wrong; allowed: ...".
#pragma once

#include "engine/geometry.hpp"
#include "engine/initial.hpp"
#include "engine/model.hpp"
#include "engine/polar_geometry.hpp"
#include "engine/solid_model.hpp"

#include "render/renderer.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hmps {

// Which masters an entry acts on: exactly one of these, checked against the built geometry by
// build_setup().
struct Plane {
    double point[3] = {0, 0, 0};
    double normal[3] = {0, 0, 1}; // unit
};
struct Selection {
    std::optional<Edge> edge;                // rectangles only
    std::optional<PolarEdge> polar_edge;     // annulus and disc only: a rim or a slit's lip
    std::optional<Box> box;                  // bounds inclusive; [x, y] corners span all z
    std::optional<Plane> plane;              // masters near the plane
    std::optional<std::array<double, 3>> at; // the nearest master
    bool at_on_plate = false;                // `at` was [x, y]: a rectangle's own plate coordinates
    std::optional<BlockFace> face;           // [solid] blocks only
};

enum class ConstraintKind { clamp, pin, free, symmetry, diaphragm, prescribed };

struct ConstraintSpec {
    ConstraintKind kind = ConstraintKind::clamp;
    Selection selection;
    double normal[3] = {0, 0, 1}; // symmetry, diaphragm: unit
    // prescribed:
    double velocity[3] = {0, 0, 0}; // m/s
    Ramp ramp;
    double stop = -1.0; // s; negative: never
    bool hold_director = false;
    std::string label;    // "constraint[1]", for messages
    std::string location; // "FILE:LINE:COL" of the entry, for checks made after reading
};

struct LoadEntry {
    LoadKind type = LoadKind::gravity;
    double vector[3] = {0, 0, 0}; // acceleration, traction, force or moment
    double pressure = 0.0;        // Pa
    Selection selection;          // point, line, moment
    Ramp ramp;
    std::string label, location;
};

struct ProbeSpec {
    std::string name;
    double at[3] = {0, 0, 0}; // reference coordinates (m)
    bool on_plate = false;    // given as [x, y]: a rectangle's own plate coordinates
};

enum class GeometryKind { rectangle, cylinder, sphere_cap, hemisphere, mesh, annulus, disc };

struct ShellSpec {
    GeometryKind kind = GeometryKind::rectangle;
    double radius = 0.0, length = 0.0;
    double angle = 0.0;              // cylinder arc (rad)
    double extent = 0.0, hole = 0.0; // sphere: polar angles (rad)
    double azimuth = 0.0;            // sphere (rad)
    double inner_radius = 0.0;       // annulus (m); its outer radius is `radius`
    bool slit = false;               // annulus, disc: cut along phi = 0
    std::string mesh_file;           // resolved against the scene file's directory
    double mesh_scale = 1.0;
    double translate[3] = {0, 0, 0};                  // m
    double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}; // row-major placement rotation
    std::string location; // "FILE:LINE:COL" of shell.file, for mesh errors
};

// [solid]: a 3-D particle block instead of a shell.
struct SolidSceneSpec {
    double size[3] = {0, 0, 0}; // m
    double spacing = 0.0;       // requested (m)
};

struct RestStart {};
struct CantileverModeStart {
    double tip_velocity = 0.0; // m/s
};
struct UniformStart {
    double velocity[3] = {0, 0, 0}; // m/s
};
struct CheckerboardStart {
    double velocity[3] = {0, 0, 0}; // m/s, with alternating sign
};
struct SpinStart {
    double rate = 0.0;                           // rad/s
    double axis[3] = {0, 0, 1};                  // unit
    std::optional<std::array<double, 3>> center; // m; nullopt: reference bounding-box centre
};
using InitialCondition = std::variant<RestStart, CantileverModeStart, UniformStart, SpinStart,
                                      RandomPerturbation, CheckerboardStart>;

// [render] and [camera]: how frames look and at which simulated times they are taken.
struct RenderSettings {
    int width = 1280, height = 720; // px
    double fps = 30.0;              // frames per second of movie time
    double time_scale = 1.0;        // simulated seconds per second of movie time
    int png_compression = 1;        // zlib level, 0..9
    render::DrawOptions draw;
    render::Camera camera;
};

// In the order of static.method's choices.
enum class StaticMethod { newton, relaxation, arc_length };

struct Scene {
    std::string file; // the scene file as given
    std::string name;
    double duration = 0.0; // s

    bool static_solve = false;           // scene.static
    double static_tolerance = 1e-6;      // relative residual
    long long static_max_iterations = 0; // steps
    int static_load_steps = 1;           // equal load increments
    bool static_linear = false;          // the linear response instead of the nonlinear one
    StaticMethod static_method = StaticMethod::newton; // static.method
    double static_load_scale = 1.0;                    // static.load_scale: multiple of the loads
    bool static_write_increments = false; // static.write_increments: a VTK frame per increment
    double static_arc_length = 0.1;       // static.arc_length: the first arc step's load increment
    double static_max_load_factor = 1.0;  // static.max_load_factor: where the arc-length path ends
    int static_arc_steps = 200;           // static.arc_steps: arc steps before not converged

    ShellSpec shell;
    // Set for a [solid] scene: then the shell's keys (shell, size, spacing, thickness, model,
    // loads, damping, contact, static) are unused and its constraints are clamped faces.
    std::optional<SolidSceneSpec> solid;
    double size[2] = {0, 0}; // rectangle side lengths (m)
    double spacing = 0.0;    // requested (m); 0 for meshes
    double thickness = 0.0;  // m
    Material material;

    Rotations rotations = Rotations::finite;
    TransverseShear transverse_shear = TransverseShear::bond;
    AcrossBond across_bond = AcrossBond::chords;
    double theta_max = 0.0;                         // rad
    double shear_stabilization = 0.01;              // alpha of the bond shear
    std::optional<bool> rotary_inertia_scaling;     // nullopt: "auto" (on when h < spacing)
    std::optional<bool> director_hourglass = false; // nullopt: "auto" (on when h < spacing)

    double safety = 0.0;        // fraction of the stable step
    double energy_growth = 0.0; // fraction of the initial total energy
    int check_interval = 1;     // steps
    double output_interval = 0; // s; 0 = automatic

    std::vector<ConstraintSpec> constraints; // in file order: later entries win
    std::vector<LoadEntry> loads;
    DampingSettings damping;
    std::vector<Obstacle> obstacles;
    ContactSettings contact;
    SelfContactSettings self_contact;
    InitialCondition initial;
    std::vector<ProbeSpec> probes;
    RenderSettings render;
};

// overrides: "key.path=value" strings from --set, applied before validation. Paths may index
// arrays of tables ("constraint[0].type"); index == current length appends an entry.
// Throws InputError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// A scene file read and parsed once, so a running session can validate a changed key without
// reading the file again: load() gives what load_scene() gives for the file's content as it
// was when constructed. Throws InputError (as load_scene) for a file that cannot be read or
// parsed.
class SceneSource {
  public:
    explicit SceneSource(std::string path);
    ~SceneSource();
    SceneSource(SceneSource&&) noexcept;
    SceneSource& operator=(SceneSource&&) noexcept;

    const std::string& path() const { return path_; }
    Scene load(const std::vector<std::string>& overrides) const;
    // The value of a key (as "damping.mass" or "load[0].acceleration") with the overrides
    // applied, as TOML text: as written, or the registry default when absent; nullopt when
    // absent without a default. Throws InputError for an unknown key.
    std::optional<std::string> value_text(const std::string& key,
                                          const std::vector<std::string>& overrides) const;

  private:
    struct Parsed;
    std::string path_;
    std::unique_ptr<const Parsed> parsed_;
};

} // namespace hmps
