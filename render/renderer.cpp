#include "renderer.hpp"

#include "camera_math.hpp"
#include "colour_bar.hpp"
#include "colour_range.hpp"
#include "director_lines.hpp"
#include "gl.hpp"
#include "ground_grid.hpp"
#include "imgui_layer.hpp"
#include "obstacle_meshes.hpp"
#include "overlay.hpp"
#include "point_sprites.hpp"
#include "quantity_text.hpp"
#include "render_targets.hpp"
#include "solid_surface.hpp"
#include "surface_mesh.hpp"

#include "engine/solid_fields.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

namespace hmps::render {

namespace {

constexpr int smallest_side = 16, largest_side = 8192;

void check_size(int width, int height) {
    if (width < smallest_side || width > largest_side || height < smallest_side ||
        height > largest_side)
        throw RenderError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                          " is outside " + std::to_string(smallest_side) + ".." +
                          std::to_string(largest_side) + " pixels per side");
}

bool finite_non_negative(double value) {
    return std::isfinite(value) && value >= 0;
}

void check_options(const DrawOptions& options, int max_samples) {
    if (options.samples < 1 || options.samples > max_samples)
        throw RenderError("samples " + std::to_string(options.samples) + " is outside 1.." +
                          std::to_string(max_samples) + " (GL_MAX_SAMPLES of this context)");
    if (!(std::isfinite(options.displacement_scale) && options.displacement_scale > 0))
        throw RenderError("displacement_scale must be a positive factor (1 = true scale)");
    if (!finite_non_negative(options.director_length))
        throw RenderError("director_length must be 0 (half the spacing) or a length in m");
    if (!finite_non_negative(options.master_radius))
        throw RenderError("master_radius must be 0 (a fifth of the spacing) or a length in m");
    if (options.colour_field && !options.automatic_range &&
        !(std::isfinite(options.range_min) && std::isfinite(options.range_max) &&
          options.range_max > options.range_min))
        throw RenderError("a fixed colour range needs finite range_min < range_max");
}

void check_data(const Model& model, const State& state, const DrawOptions& options,
                const FrameInfo* info) {
    const std::size_t coordinates = 3 * static_cast<std::size_t>(model.masters);
    if (state.position.size() != coordinates || state.director.size() != coordinates)
        throw RenderError("state has " + std::to_string(state.position.size() / 3) +
                          " positions and " + std::to_string(state.director.size() / 3) +
                          " directors for a model of " + std::to_string(model.masters) +
                          " masters");
    if (model.reference_position.size() != coordinates ||
        model.support.size() != static_cast<std::size_t>(model.masters))
        throw RenderError("model's per-master arrays do not match its master count");
    const auto is_master = [&](int i) { return i >= 0 && i < model.masters; };
    if (!std::all_of(model.surface_triangles.begin(), model.surface_triangles.end(), is_master) ||
        model.surface_triangles.size() % 3 != 0)
        throw RenderError("model's surface triangles name masters it does not have");
    if (options.slaves &&
        (model.stencil_offset.size() != static_cast<std::size_t>(model.slaves) + 1 ||
         !std::all_of(model.stencil_master.begin(), model.stencil_master.end(), is_master)))
        throw RenderError("model's slave stencils do not match its masters");
    if (info && !std::all_of(info->probe_masters.begin(), info->probe_masters.end(), is_master))
        throw RenderError("a probe names a master the model does not have");
}

void check_solid_data(const SolidModel& model, const SolidState& state, const DrawOptions& options,
                      const FrameInfo* info) {
    const std::size_t masters = static_cast<std::size_t>(model.masters);
    if (model.counts[0] * model.counts[1] * model.counts[2] != model.masters ||
        model.reference_position.size() != 3 * masters || model.fixed.size() != masters)
        throw RenderError("solid model's per-master arrays do not match its lattice of " +
                          std::to_string(model.masters) + " masters");
    if (state.position.size() != 3 * masters)
        throw RenderError("solid state has " + std::to_string(state.position.size() / 3) +
                          " positions for a model of " + std::to_string(model.masters) +
                          " masters");
    if (options.colour_field && !solid_has_field(*options.colour_field))
        throw RenderError(std::string("colour field \"") + describe(*options.colour_field).name +
                          "\" is a shell quantity; a solid is coloured by displacement or "
                          "vertical displacement");
    const auto is_master = [&](int i) { return i >= 0 && i < model.masters; };
    if (info && !std::all_of(info->probe_masters.begin(), info->probe_masters.end(), is_master))
        throw RenderError("a probe names a master the model does not have");
}

bool is_light(Color c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b > 0.5f;
}

glm::vec3 rgb(Color c) {
    return {c.r, c.g, c.b};
}

glm::vec3 position_of(const std::vector<double>& position, int i) {
    return {position[3 * i], position[3 * i + 1], position[3 * i + 2]};
}

glm::vec3 position_of(const State& state, int i) {
    return position_of(state.position, i);
}

double smallest_spacing(const SolidModel& model) {
    return std::min({model.spacing[0], model.spacing[1], model.spacing[2]});
}

// Of the reference surface triangles.
double longest_edge(const Model& model) {
    const std::vector<double>& X = model.reference_position;
    double longest = 0;
    for (std::size_t t = 0; t + 2 < model.surface_triangles.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
            const int a = model.surface_triangles[t + e];
            const int b = model.surface_triangles[t + (e + 1) % 3];
            longest = std::max(longest, std::hypot(X[3 * a] - X[3 * b], X[3 * a + 1] - X[3 * b + 1],
                                                   X[3 * a + 2] - X[3 * b + 2]));
        }
    return longest;
}

} // namespace

struct Renderer::Impl {
    Impl(OffscreenContext& context, int width, int height)
        : context(context), width(width), height(height) {
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    }

    void colour_range(const DrawOptions& options, double time, double& lo, double& hi);
    const State& displayed(const Model& model, const State& state, double scale);
    FrameBand lay_out_text(const DrawOptions& options, const FrameInfo* info, double lo, double hi);
    FrameBand lay_out_interactive(const DrawOptions& options, const FrameInfo* info, double lo,
                                  double hi, const InteractiveFrame& interactive);
    FrameBand begin_text(const DrawOptions& options, const FrameInfo* info, double lo, double hi,
                         const InteractiveFrame* interactive, bool& text);
    void finish_frame(bool text, const InteractiveFrame* interactive, Image& image);
    void remember_view(const ViewTransform& transform, const FrameBand& band,
                       const DrawOptions& options);
    void build_sprites(const Model& model, const State& state, const DrawOptions& options,
                       const FrameInfo* info);
    void draw_scene(const Model& model, const State& state, const DrawOptions& options,
                    const FrameInfo* info, const Bounds& framing, const ViewTransform& transform,
                    double lo, double hi);
    const std::vector<double>& displayed(const SolidModel& model, const SolidState& state,
                                         double scale);
    void build_solid_sprites(const SolidModel& model, const std::vector<double>& position,
                             const DrawOptions& options, const FrameInfo* info);
    void draw_solid_scene(const SolidModel& model, const std::vector<double>& position,
                          const DrawOptions& options, const FrameInfo* info, const Bounds& framing,
                          const ViewTransform& transform, double lo, double hi);
    SceneView begin_scene(const DrawOptions& options, const ViewTransform& transform);

    OffscreenContext& context;
    int width, height;
    int max_samples = 1;
    RenderTargets targets;
    SurfaceMesh surface;
    PointSprites sprites;
    DirectorLines directors;
    GroundGrid ground;
    ObstacleMeshes obstacles;
    ImguiLayer imgui;
    // Reused from frame to frame.
    std::vector<double> field_values;
    WideningRange automatic_range;
    State exaggerated; // positions and directors only, for displacement_scale != 1
    SolidSurface solid_surface;
    std::vector<double> solid_exaggerated; // the solid's positions for displacement_scale != 1
    std::vector<Sprite> master_sprites, marker_sprites, slave_sprites;
    std::vector<GroundPlane> planes; // of the plane obstacles
    std::vector<std::uint8_t> staging;
    DrawnView last_view;
    // ImGui's clock in interactive frames.
    std::optional<std::chrono::steady_clock::time_point> last_interactive_frame;
};

void Renderer::Impl::colour_range(const DrawOptions& options, double time, double& lo, double& hi) {
    if (!options.automatic_range) {
        lo = options.range_min, hi = options.range_max;
        automatic_range.restart();
        return;
    }
    const ValueRange range = options.range_only_widens
                                 ? automatic_range.update(*options.colour_field, time, field_values)
                                 : finite_extremes(field_values);
    lo = range.lo, hi = range.hi;
}

// The state as drawn: X + s (r - X) and normalize(D + s (d - D)).
const State& Renderer::Impl::displayed(const Model& model, const State& state, double scale) {
    if (scale == 1.0) return state;
    exaggerated.position.resize(state.position.size());
    exaggerated.director.resize(state.director.size());
    for (int i = 0; i < model.masters; ++i) {
        double d[3], length = 0;
        for (int k = 0; k < 3; ++k) {
            const int c = 3 * i + k;
            const double X = model.reference_position[c], D = model.reference_director[c];
            exaggerated.position[c] = X + scale * (state.position[c] - X);
            d[k] = D + scale * (state.director[c] - D);
            length += d[k] * d[k];
        }
        length = std::sqrt(length);
        for (int k = 0; k < 3; ++k)
            exaggerated.director[3 * i + k] =
                length > 0 ? d[k] / length : model.reference_director[3 * i + k];
    }
    return exaggerated;
}

// Starts the ImGui frame and lays out the colour bar and the overlay panel; ImGui draws them
// once the scene is resolved. Returns the band of the frame they leave to the shell.
FrameBand Renderer::Impl::lay_out_text(const DrawOptions& options, const FrameInfo* info, double lo,
                                       double hi) {
    const bool colour_bar = options.colour_bar && options.colour_field;
    const bool panel = options.overlay && info;
    const bool light = is_light(options.background);
    FrameBand band;
    const auto lay_out = [&] {
        imgui.begin_frame(width, height, light);
        if (colour_bar)
            band.right = draw_colour_bar({*options.colour_field, lo, hi}, width, height,
                                         imgui.text_height(), light) /
                         width;
        if (panel)
            band.left = draw_overlay(*info, overlay_layout(height, imgui.text_height()),
                                     imgui.text_height(), options.displacement_scale) /
                        width;
    };
    // ImGui sizes a panel from the content of the frame before (and shows a new one only from
    // its second frame), so every frame is laid out twice: the panel then fits this frame's
    // text, where a time or step that just gained a digit would be clipped. The extra pass
    // builds a few hundred vertices and draws nothing.
    if (panel) {
        lay_out();
        imgui.discard_frame();
    }
    lay_out();
    // In a frame too small for its text, the text covers the shell rather than squeezing it
    // into a sliver.
    return band.right - band.left < 0.4 ? FrameBand{} : band;
}

// An interactive frame: one layout pass (a discarded pass would eat the input fed to it), the
// overlay, then the controls, whose left edge the colour bar moves beside.
FrameBand Renderer::Impl::lay_out_interactive(const DrawOptions& options, const FrameInfo* info,
                                              double lo, double hi,
                                              const InteractiveFrame& interactive) {
    using clock = std::chrono::steady_clock;
    const clock::time_point now = clock::now();
    // Double clicks and key repeat need the real clock; a stalled frame must not jump
    // ImGui's timers by seconds, nor may two frames in a row give it a zero step.
    float delta_time = 1.0f / 30.0f;
    if (last_interactive_frame)
        delta_time = std::clamp(std::chrono::duration<float>(now - *last_interactive_frame).count(),
                                1.0f / 240.0f, 0.25f);
    last_interactive_frame = now;
    imgui.begin_frame(width, height, is_light(options.background), delta_time,
                      interactive.feed_input);
    FrameBand band;
    if (options.overlay && info)
        band.left = draw_overlay(*info, overlay_layout(height, imgui.text_height()),
                                 imgui.text_height(), options.displacement_scale) /
                    width;
    float controls_left = static_cast<float>(width);
    if (interactive.controls) {
        imgui.begin_controls();
        controls_left = std::clamp(interactive.controls(), 0.0f, static_cast<float>(width));
        imgui.end_controls();
    }
    band.right = controls_left / width;
    if (options.colour_bar && options.colour_field)
        band.right =
            draw_colour_bar({*options.colour_field, lo, hi}, static_cast<int>(controls_left),
                            height, imgui.text_height(), is_light(options.background)) /
            width;
    if (band.right - band.left >= 0.4) return band;
    // Too narrow between the overlay and the controls: the overlay, which takes no input, may
    // cover the shell, the controls should not.
    return band.right >= 0.4 ? FrameBand{0.0, band.right} : FrameBand{};
}

// Starts the ImGui frame when the frame has text or is interactive (text says which); returns
// the band left to the shell.
FrameBand Renderer::Impl::begin_text(const DrawOptions& options, const FrameInfo* info, double lo,
                                     double hi, const InteractiveFrame* interactive, bool& text) {
    if (interactive) {
        text = true;
        return lay_out_interactive(options, info, lo, hi, *interactive);
    }
    text = (options.colour_bar && options.colour_field) || (options.overlay && info);
    return text ? lay_out_text(options, info, lo, hi) : FrameBand{};
}

// Draws the ImGui frame over the resolved scene and reads the frame back. The resolved
// framebuffer is single-sample and read_back does not resolve again, so the controls drawn
// after the first read-back land on top of what it read and the second one reads both.
void Renderer::Impl::finish_frame(bool text, const InteractiveFrame* interactive, Image& image) {
    if (!interactive) {
        if (text) imgui.end_frame();
        targets.read_back(image, staging);
        last_view.input_windows.clear();
        return;
    }
    imgui.end_frame_in_two_passes([&] {
        if (interactive->without_controls)
            targets.read_back(*interactive->without_controls, staging);
    });
    targets.read_back(image, staging);
    imgui.input_windows(last_view.input_windows);
}

void Renderer::Impl::remember_view(const ViewTransform& transform, const FrameBand& band,
                                   const DrawOptions& options) {
    last_view.transform = transform;
    last_view.band = band;
    last_view.displacement_scale = options.displacement_scale;
    last_view.width = width, last_view.height = height;
}

void Renderer::Impl::build_sprites(const Model& model, const State& state,
                                   const DrawOptions& options, const FrameInfo* info) {
    const float radius =
        static_cast<float>(options.master_radius > 0 ? options.master_radius : 0.2 * model.spacing);
    master_sprites.clear();
    marker_sprites.clear();
    slave_sprites.clear();
    for (int i = 0; i < model.masters; ++i) {
        const Support support = model.support[i];
        if (options.markers && support != Support::free)
            marker_sprites.push_back(
                {position_of(state, i),
                 rgb(support == Support::clamp ? options.clamp_colour : options.pin_colour),
                 radius});
        else if (options.masters)
            master_sprites.push_back({position_of(state, i), rgb(options.master_colour), radius});
    }
    if (options.markers && info)
        for (const int i : info->probe_masters)
            marker_sprites.push_back(
                {position_of(state, i), rgb(options.probe_colour), 1.8f * radius});
    if (options.slaves)
        for (int s = 0; s < model.slaves; ++s) {
            // At the midpoint of its bond: the stencil's first two masters are its end points.
            const int a = model.stencil_master[model.stencil_offset[s]];
            const int b = model.stencil_master[model.stencil_offset[s] + 1];
            slave_sprites.push_back({0.5f * (position_of(state, a) + position_of(state, b)),
                                     rgb(options.slave_colour), 0.5f * radius});
        }
}

// Binds and clears the scene's framebuffer; returns the view every drawable takes.
SceneView Renderer::Impl::begin_scene(const DrawOptions& options, const ViewTransform& transform) {
    SceneView view;
    view.view = glm::mat4(transform.view);
    view.projection = glm::mat4(transform.projection);
    view.up_in_view = glm::mat3(view.view) * glm::vec3(0.0f, 0.0f, 1.0f);
    view.orthographic = transform.orthographic;
    view.height = height;

    targets.bind_scene();
    const Color& background = options.background;
    glClearColor(background.r, background.g, background.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    return view;
}

void Renderer::Impl::draw_scene(const Model& model, const State& state, const DrawOptions& options,
                                const FrameInfo* info, const Bounds& framing,
                                const ViewTransform& transform, double lo, double hi) {
    const SceneView view = begin_scene(options, transform);
    const Color& background = options.background;

    if (options.surface) {
        SurfaceColouring colouring;
        colouring.values = options.colour_field ? &field_values : nullptr;
        colouring.lo = lo, colouring.hi = hi;
        colouring.plain = options.surface_colour;
        surface.draw(model, state, colouring, view);
    }
    planes.clear();
    for (const Obstacle& obstacle : model.contact.obstacles)
        if (obstacle.kind == ObstacleKind::plane) planes.push_back(ground_on(obstacle, framing));
    if (options.obstacles && !model.contact.obstacles.empty())
        obstacles.draw(model.contact.obstacles,
                       depth_push(model.contact.obstacles, longest_edge(model)), planes,
                       options.obstacle_colour, background, transform.eye, view);

    // Pixel sizes are tuned on 720-line frames and scale with the height.
    const float frame_scale = static_cast<float>(height) / 720.0f;
    const bool multisampled = options.samples > 1;
    build_sprites(model, state, options, info);
    sprites.draw(master_sprites, 1.0f, multisampled, view);
    sprites.draw(marker_sprites, std::max(2.0f, 3.0f * frame_scale), multisampled, view);
    sprites.draw(slave_sprites, 1.0f, multisampled, view);

    if (options.directors) {
        // The lattice spacing's size on screen at the target's depth.
        const double depth =
            transform.orthographic ? 1.0 : glm::length(transform.eye - transform.target);
        const double spacing_pixels =
            model.spacing * transform.projection[1][1] * 0.5 * height / depth;
        const int stride = director_stride(spacing_pixels, 10.0 * frame_scale);
        const double length =
            options.director_length > 0 ? options.director_length : 0.5 * stride * model.spacing;
        directors.draw(model, state, stride, length, options.director_colour,
                       std::max(1.0f, frame_scale), view);
    }
    if (options.ground && planes.empty())
        ground.draw(ground_below(framing), state.position, transform.eye, background, false, view);
    else if (options.ground)
        for (const GroundPlane& plane : planes)
            ground.draw(plane, state.position, transform.eye, background, options.obstacles, view);
    targets.resolve();
}

// The solid's positions as drawn: X + s (r - X).
const std::vector<double>& Renderer::Impl::displayed(const SolidModel& model,
                                                     const SolidState& state, double scale) {
    if (scale == 1.0) return state.position;
    solid_exaggerated.resize(state.position.size());
    for (std::size_t c = 0; c < state.position.size(); ++c) {
        const double X = model.reference_position[c];
        solid_exaggerated[c] = X + scale * (state.position[c] - X);
    }
    return solid_exaggerated;
}

void Renderer::Impl::build_solid_sprites(const SolidModel& model,
                                         const std::vector<double>& position,
                                         const DrawOptions& options, const FrameInfo* info) {
    const float radius = static_cast<float>(
        options.master_radius > 0 ? options.master_radius : 0.2 * smallest_spacing(model));
    master_sprites.clear();
    marker_sprites.clear();
    for (int i = 0; i < model.masters; ++i) {
        if (options.markers && model.fixed[i])
            marker_sprites.push_back({position_of(position, i), rgb(options.clamp_colour), radius});
        else if (options.masters)
            master_sprites.push_back(
                {position_of(position, i), rgb(options.master_colour), radius});
    }
    if (options.markers && info)
        for (const int i : info->probe_masters)
            marker_sprites.push_back(
                {position_of(position, i), rgb(options.probe_colour), 1.8f * radius});
}

void Renderer::Impl::draw_solid_scene(const SolidModel& model, const std::vector<double>& position,
                                      const DrawOptions& options, const FrameInfo* info,
                                      const Bounds& framing, const ViewTransform& transform,
                                      double lo, double hi) {
    const SceneView view = begin_scene(options, transform);
    if (options.surface) {
        SurfaceColouring colouring;
        colouring.values = options.colour_field ? &field_values : nullptr;
        colouring.lo = lo, colouring.hi = hi;
        colouring.plain = options.surface_colour;
        solid_surface.update(model, position, colouring.values);
        surface.draw(solid_surface.triangles(), solid_surface.positions(), solid_surface.normals(),
                     solid_surface.values(), colouring, view);
    }
    const float frame_scale = static_cast<float>(height) / 720.0f;
    const bool multisampled = options.samples > 1;
    build_solid_sprites(model, position, options, info);
    sprites.draw(master_sprites, 1.0f, multisampled, view);
    sprites.draw(marker_sprites, std::max(2.0f, 3.0f * frame_scale), multisampled, view);
    if (options.ground)
        ground.draw(ground_below(framing), position, transform.eye, options.background, false,
                    view);
    targets.resolve();
}

Renderer::Renderer(OffscreenContext& context, int width, int height) {
    check_size(width, height);
    context.make_current();
    impl_ = std::make_unique<Impl>(context, width, height);
}

Renderer::~Renderer() {
    // The GL objects die with impl_; they belong to this renderer's context.
    try {
        impl_->context.make_current();
    } catch (const RenderError&) {
        // Nothing else can be done in a destructor; the context is on its way out too.
    }
}

void Renderer::resize(int width, int height) {
    check_size(width, height);
    impl_->width = width, impl_->height = height;
}

int Renderer::max_samples() const {
    return impl_->max_samples;
}

int Renderer::width() const {
    return impl_->width;
}
int Renderer::height() const {
    return impl_->height;
}

Image Renderer::draw(const Model& model, const State& state, const DrawOptions& options,
                     const Camera& camera, const FrameInfo* overlay) {
    Image image;
    draw(model, state, options, camera, overlay, image);
    return image;
}

void Renderer::draw(const Model& model, const State& state, const DrawOptions& options,
                    const Camera& camera, const FrameInfo* overlay, Image& image) {
    draw(model, state, options, camera, overlay, image, nullptr);
}

void Renderer::draw(const Model& model, const State& state, const DrawOptions& options,
                    const Camera& camera, const FrameInfo* overlay, Image& image,
                    const InteractiveFrame* interactive) {
    Impl& m = *impl_;
    m.context.make_current();
    check_options(options, m.max_samples);
    check_data(model, state, options, overlay);
    m.targets.configure(m.width, m.height, options.samples);

    double lo = 0, hi = 0;
    if (options.colour_field) {
        master_field(model, state, *options.colour_field, m.field_values);
        m.colour_range(options, state.time, lo, hi);
    }
    // The text goes first: the colour bar's and the panel's widths decide where the camera
    // frames the shell.
    bool text = false;
    const FrameBand band = m.begin_text(options, overlay, lo, hi, interactive, text);
    const State& drawn = m.displayed(model, state, options.displacement_scale);
    const Bounds framing = framing_bounds(model, drawn);
    const ViewTransform transform =
        view_transform(camera, framing, static_cast<double>(m.width) / m.height, band);
    m.draw_scene(model, drawn, options, overlay, framing, transform, lo, hi);
    m.remember_view(transform, band, options);
    m.finish_frame(text, interactive, image);
}

Image Renderer::draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
                     const Camera& camera, const FrameInfo* overlay) {
    Image image;
    draw(model, state, options, camera, overlay, image);
    return image;
}

void Renderer::draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
                    const Camera& camera, const FrameInfo* overlay, Image& image) {
    draw(model, state, options, camera, overlay, image, nullptr);
}

void Renderer::draw(const SolidModel& model, const SolidState& state, const DrawOptions& options,
                    const Camera& camera, const FrameInfo* overlay, Image& image,
                    const InteractiveFrame* interactive) {
    Impl& m = *impl_;
    m.context.make_current();
    check_options(options, m.max_samples);
    check_solid_data(model, state, options, overlay);
    m.targets.configure(m.width, m.height, options.samples);

    double lo = 0, hi = 0;
    if (options.colour_field) {
        solid_master_field(model, state, *options.colour_field, m.field_values);
        m.colour_range(options, state.time, lo, hi);
    }
    bool text = false;
    const FrameBand band = m.begin_text(options, overlay, lo, hi, interactive, text);
    const std::vector<double>& drawn = m.displayed(model, state, options.displacement_scale);
    const Bounds framing = framing_bounds(point_bounds(model.reference_position),
                                          point_bounds(drawn), smallest_spacing(model));
    const ViewTransform transform =
        view_transform(camera, framing, static_cast<double>(m.width) / m.height, band);
    m.draw_solid_scene(model, drawn, options, overlay, framing, transform, lo, hi);
    m.remember_view(transform, band, options);
    m.finish_frame(text, interactive, image);
}

const DrawnView& Renderer::last_view() const {
    return impl_->last_view;
}

} // namespace hmps::render
