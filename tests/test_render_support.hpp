// The scene the render tests draw: the seed's 10 m cantilever plate (clamped along x = 0) at
// 1 m spacing, bent by hand into u_z = c x^2 with its directors tilted to stay normal.
#pragma once

#include "engine/forces.hpp"
#include "engine/geometry.hpp"
#include "engine/model.hpp"
#include "engine/state.hpp"
#include "render/image.hpp"
#include "render/offscreen_context.hpp"
#include "render/renderer.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <memory>

namespace hmps::test {

// far_edge: the support of the edge x = 10 m (free for the cantilever).
inline Model render_cantilever_model(Support far_edge = Support::free) {
    const ShellGeometry geometry = make_rectangle({10.0, 10.0, 1.0});
    ModelSettings settings;
    settings.thickness = 2.0;
    settings.material = {1.0e6, 0.4, 1000.0};
    settings.support.assign(geometry.masters(), Support::free);
    for (const int i : select_edge(geometry, Edge::x_min))
        settings.support[i] = Support::clamp;
    for (const int i : select_edge(geometry, Edge::x_max))
        settings.support[i] = far_edge;
    return build_model(geometry, settings);
}

// u_z = curvature x^2, d = (-2 curvature x, 0, 1) normalised; forces (and so the energy
// fields) recomputed.
inline State bent_cantilever_state(const Model& model, double curvature) {
    State state = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i) {
        const double x = model.reference_position[3 * i];
        state.position[3 * i + 2] += curvature * x * x;
        const double slope = 2 * curvature * x, norm = std::sqrt(1 + slope * slope);
        state.director[3 * i] = -slope / norm;
        state.director[3 * i + 1] = 0.0;
        state.director[3 * i + 2] = 1.0 / norm;
    }
    compute_forces(model, state);
    return state;
}

// One context for the whole test executable: OSMesa contexts are cheap, but llvmpipe's
// shader compiles are not, and every renderer compiles its own.
inline render::OffscreenContext& shared_render_context() {
    static const std::unique_ptr<render::OffscreenContext> context = render::make_osmesa_context();
    context->make_current();
    return *context;
}

struct Rgb {
    int r = 0, g = 0, b = 0; // 0..255
};

inline Rgb pixel(const render::Image& image, int x, int y) {
    const std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
    return {p[0], p[1], p[2]};
}

inline Rgb to_rgb(render::Color c) {
    return {static_cast<int>(std::lround(255 * c.r)), static_cast<int>(std::lround(255 * c.g)),
            static_cast<int>(std::lround(255 * c.b))};
}

// Within tolerance on every channel.
inline bool near(Rgb a, Rgb b, int tolerance) {
    return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
           std::abs(a.b - b.b) <= tolerance;
}

inline int count_pixels(const render::Image& image, const std::function<bool(Rgb)>& test) {
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            count += test(pixel(image, x, y));
    return count;
}

} // namespace hmps::test
