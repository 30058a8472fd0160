// The frame's framebuffer objects. OSMesa has no multisampled framebuffer of its own, so the
// scene is drawn into a multisampled one and resolved into a single-sample one, which the
// overlay is drawn onto and the pixels are read back from. With one sample the scene is drawn
// straight into the single-sample framebuffer.
#pragma once

#include "gl_resources.hpp"
#include "image.hpp"

#include <cstdint>
#include <vector>

namespace hmps::render {

class RenderTargets {
  public:
    // Recreates the attachments only when the size or the sample count changed.
    void configure(int width, int height, int samples);

    void bind_scene() const;
    // Resolves the scene (when multisampled) and leaves the single-sample framebuffer bound.
    void resolve() const;
    // The single-sample colour as an image, top row first; staging is reused between frames.
    void read_back(Image& image, std::vector<std::uint8_t>& staging) const;

  private:
    int width_ = 0, height_ = 0, samples_ = 0;
    GlHandle multisample_framebuffer_, multisample_colour_, multisample_depth_;
    GlHandle resolved_framebuffer_, resolved_colour_, resolved_depth_;
};

} // namespace hmps::render
