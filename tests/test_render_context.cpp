// The off-screen OpenGL context: created without a display, core profile 3.3 or newer.
#include "render/offscreen_context.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include <catch2/catch.hpp>

#include <cstdio>

using namespace hmps;
using namespace hmps::render;

TEST_CASE("an OSMesa context is created and reports OpenGL 3.3 or newer", "[render]") {
    const std::unique_ptr<OffscreenContext> context = make_osmesa_context();
    REQUIRE(context);
    const std::string version = context->gl_version();
    INFO("GL_VERSION " << version << ", GL_RENDERER " << context->gl_renderer());
    int major = 0, minor = 0;
    REQUIRE(std::sscanf(version.c_str(), "%d.%d", &major, &minor) == 2);
    CHECK(major * 10 + minor >= 33);
    CHECK(version.find("Core Profile") != std::string::npos);
    CHECK_FALSE(context->gl_renderer().empty());
}

TEST_CASE("two renderers share a context and outlive each other", "[render]") {
    OffscreenContext& context = test::shared_render_context();
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.05);
    DrawOptions options;
    options.colour_field = Field::vertical_displacement;
    FrameInfo info;
    info.scene = "two renderers";
    const Camera camera;

    Image first_before, second_before;
    auto second = std::make_unique<Renderer>(context, 160, 90);
    {
        Renderer first(context, 160, 90);
        first_before = first.draw(model, state, options, camera, &info);
        second_before = second->draw(model, state, options, camera, &info);
        CHECK(first_before.rgb == second_before.rgb);
    }
    // The first renderer's GL objects and ImGui context are gone; the second's are intact.
    CHECK(second->draw(model, state, options, camera, &info).rgb == second_before.rgb);
}
