// An off-screen OpenGL context: no display, no window, no X server. Kept behind this small
// interface so another backend (EGL surfaceless; recent Mesa dropped OSMesa) can be added
// without touching the drawing code.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace hmps::render {

class RenderError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class OffscreenContext {
  public:
    virtual ~OffscreenContext() = default;
    virtual void make_current() = 0;
    virtual std::string gl_version() const = 0;  // GL_VERSION of the current context
    virtual std::string gl_renderer() const = 0; // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
};

// An OpenGL 3.3+ core-profile context through OSMesa, current on return. The default
// framebuffer is a small dummy: drawing goes to the renderer's own framebuffer objects.
// Throws RenderError with the reason when it cannot be created.
std::unique_ptr<OffscreenContext> make_osmesa_context();

} // namespace hmps::render
