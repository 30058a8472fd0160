// Draws what the engine exposes (a const Model and State of a shell, or a SolidModel and
// SolidState of a 3-D block) into an off-screen framebuffer and reads it back. Never changes
// the engine's data.
#pragma once

#include "drawn_view.hpp"
#include "image.hpp"
#include "offscreen_context.hpp"
#include "view_transform.hpp"

#include "engine/diagnostics.hpp"
#include "engine/fields.hpp"
#include "engine/model.hpp"
#include "engine/solid_step.hpp"
#include "engine/state.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hmps::render {

struct Color {
    float r = 0, g = 0, b = 0; // 0..1
};

enum class Projection { perspective, orthographic };

struct Camera {
    // Orbit about the target (degrees; elevation from the x-y plane, azimuth from +x about +z).
    double azimuth = -60.0, elevation = 30.0;
    double distance = 0.0;           // m; 0 = fit the shell's bounding box in view
    bool auto_target = true;         // target = centre of framing_bounds() in camera_math.hpp:
                                     // the reference box grown for the deformation
    double target[3] = {0, 0, 0};    // m, used when !auto_target
    bool look_at = false;            // use position/target/up instead of the orbit
    double position[3] = {0, 0, 10}; // m
    double up[3] = {0, 0, 1};
    double field_of_view = 35.0; // degrees, vertical (perspective)
    Projection projection = Projection::perspective;
};

struct DrawOptions {
    bool surface = true;   // smooth-shaded, two-sided mid-surface
    bool masters = false;  // masters as shaded spheres (point sprites)
    bool slaves = false;   // slaves as small points at bond midpoints
    bool directors = true; // line from each master along its director (on a lattice finer
                           // than ~10 pixels, from every n-th master along each direction)
    bool ground = true;    // ground grid below the shell, or on the plane obstacles
    bool obstacles = true; // the model's contact obstacles, matte in obstacle_colour
    bool markers = true;   // clamped/pinned masters and probes marked
    bool colour_bar = true;
    bool overlay = true;               // Dear ImGui panel (needs a FrameInfo)
    std::optional<Field> colour_field; // none: plain surface colour
    bool automatic_range = true; // else [range_min, range_max]; a fixed range does not flicker
    // An automatic range spans every frame this renderer drew since the field changed or the
    // time went back, so it only widens and a movie's colours do not rescale every frame
    // (colour_range.hpp); false: each frame's own extremes.
    bool range_only_widens = true;
    double range_min = 0.0, range_max = 1.0;
    double director_length = 0.0; // m; 0 = half the spacing of the drawn directors
    // Drawn displacements and director rotations are this many times the real ones, so a
    // millimetre vibration of a 10 m plate can be seen. Display only; colours stay true.
    double displacement_scale = 1.0;
    double master_radius = 0.0; // m; 0 = a fifth of the spacing
    Color background{1.0f, 1.0f, 1.0f};
    Color surface_colour{0.70f, 0.75f, 0.85f};
    Color obstacle_colour{0.50f, 0.53f, 0.58f}; // a neutral slate: not on the colour map
    Color master_colour{0.25f, 0.28f, 0.36f};
    Color slave_colour{0.45f, 0.45f, 0.48f};
    Color director_colour{0.09f, 0.11f, 0.18f};
    Color clamp_colour{0.85f, 0.12f, 0.10f}; // markers of clamped masters
    Color pin_colour{1.00f, 0.55f, 0.00f};   // of pinned masters
    Color probe_colour{0.80f, 0.10f, 0.80f}; // of FrameInfo::probe_masters, drawn larger
    int samples = 4; // multisampling, 1 (off) .. GL_MAX_SAMPLES (4 on llvmpipe)
};

// What the overlay shows; spans stay valid during draw().
struct FrameInfo {
    std::string scene;
    double time = 0.0; // s
    long long step = 0;
    Energies energies;
    // A solid block: no rotations and no split of the strain energy, so the panel shows
    // energies.kinetic() and energies.strain() as one line each.
    bool solid = false;
    double energy_error = 0.0; // relative
    double steps_per_second = 0.0;
    std::vector<int> probe_masters;          // marked in the image
    std::vector<float> probe_history_time;   // for the live plot
    std::vector<float> probe_history_uz;     // first probe's vertical displacement
    std::vector<float> energy_error_history; // relative energy error at the same times
};

// What an interactive frame (hmps serve) adds to a drawing: input for ImGui, the controls
// window(s), and optionally a second image without the controls (the movie's frame).
struct InteractiveFrame {
    // Called with the ImGui context current, before the frame's single NewFrame: feeds the
    // queued input into ImGui::GetIO().
    std::function<void()> feed_input;
    // Called inside the frame after the overlay: draws the controls window(s) and returns their
    // left edge in pixels (the frame's width if none). The camera frames the shell left of it
    // and the colour bar moves beside it.
    std::function<float()> controls;
    // When set, also receives the frame as drawn without the controls' windows (and their
    // popups): scene, overlay and colour bar, what `record` would write.
    Image* without_controls = nullptr;
};

class Renderer {
  public:
    // Needs a current context; compiles shaders and creates the framebuffers.
    Renderer(OffscreenContext& context, int width, int height);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void resize(int width, int height); // 16..8192 per side; throws RenderError
    int width() const;
    int height() const;

    // Largest DrawOptions::samples this context supports (GL_MAX_SAMPLES).
    int max_samples() const;

    // Draws and reads back one frame (top row first). Throws RenderError for options, a camera
    // or a state it cannot draw (array sizes that do not match the model, indices out of range).
    Image draw(const Model& model, const State& state, const DrawOptions& options,
               const Camera& camera, const FrameInfo* overlay);
    // The same into an image whose storage is reused from frame to frame.
    void draw(const Model& model, const State& state, const DrawOptions& options,
              const Camera& camera, const FrameInfo* overlay, Image& image);
    // An interactive frame (interactive may be nullptr: the draw above). It is laid out in one
    // ImGui pass, so a panel that changed size shows it a frame late (the input reaches the one
    // frame that is drawn), and ImGui's clock is the real time since the last interactive frame,
    // clamped to [1/240, 0.25] s (double clicks and key repeat need it).
    void draw(const Model& model, const State& state, const DrawOptions& options,
              const Camera& camera, const FrameInfo* overlay, Image& image,
              const InteractiveFrame* interactive);

    // A solid block: its outer faces (DrawOptions::surface), coloured by displacement or
    // vertical_displacement (any other colour_field throws RenderError), masters, markers of
    // the fixed masters and probes, ground, colour bar and overlay. A block has no directors,
    // slaves drawn or obstacles: those options are ignored.
    Image draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
               const Camera& camera, const FrameInfo* overlay);
    void draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
              const Camera& camera, const FrameInfo* overlay, Image& image);
    void draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
              const Camera& camera, const FrameInfo* overlay, Image& image,
              const InteractiveFrame* interactive);

    // The view, band and input windows of the last frame drawn (any overload).
    const DrawnView& last_view() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace hmps::render
