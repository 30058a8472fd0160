#include "offscreen_context.hpp"

#include "gl.hpp"

#include <GL/osmesa.h>

#include <array>
#include <cstdint>

namespace hmps::render {

namespace {

std::string gl_string(GLenum name) {
    const auto* text = reinterpret_cast<const char*>(glGetString(name));
    return text ? text : "";
}

class OsmesaContext final : public OffscreenContext {
  public:
    OsmesaContext() {
        // Core profile, newest first; OSMesa returns at least the version asked for.
        for (const auto [major, minor] : {std::array{4, 5}, std::array{3, 3}}) {
            const int attributes[] = {OSMESA_FORMAT,
                                      OSMESA_RGBA,
                                      OSMESA_DEPTH_BITS,
                                      0, // the renderer's framebuffer objects have their own
                                      OSMESA_PROFILE,
                                      OSMESA_CORE_PROFILE,
                                      OSMESA_CONTEXT_MAJOR_VERSION,
                                      major,
                                      OSMESA_CONTEXT_MINOR_VERSION,
                                      minor,
                                      0};
            context_ = OSMesaCreateContextAttribs(attributes, nullptr);
            if (context_) break;
        }
        if (!context_)
            throw RenderError("OSMesa could not create an OpenGL 3.3 core-profile context");
        make_current();
        version_ = gl_string(GL_VERSION);
        renderer_ = gl_string(GL_RENDERER);
    }

    ~OsmesaContext() override { OSMesaDestroyContext(context_); }
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    void make_current() override {
        if (!OSMesaMakeCurrent(context_, dummy_buffer_.data(), GL_UNSIGNED_BYTE, dummy_side,
                               dummy_side))
            throw RenderError("OSMesa could not make its context current");
    }

    std::string gl_version() const override { return version_; }
    std::string gl_renderer() const override { return renderer_; }

  private:
    static constexpr int dummy_side = 4;
    OSMesaContext context_ = nullptr;
    std::array<std::uint8_t, dummy_side * dummy_side * 4> dummy_buffer_{};
    std::string version_, renderer_;
};

} // namespace

std::unique_ptr<OffscreenContext> make_osmesa_context() {
    return std::make_unique<OsmesaContext>();
}

} // namespace hmps::render
