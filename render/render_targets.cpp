#include "render_targets.hpp"

#include "offscreen_context.hpp"

#include <cstring>
#include <string>

namespace hmps::render {

namespace {

GlHandle make_renderbuffer(int width, int height, int samples, GLenum format) {
    GlHandle renderbuffer(GlKind::renderbuffer);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffer.id());
    if (samples > 1)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    else
        glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    return renderbuffer;
}

GlHandle make_framebuffer(const GlHandle& colour, const GlHandle& depth) {
    GlHandle framebuffer(GlKind::framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw RenderError("framebuffer incomplete (glCheckFramebufferStatus " +
                          std::to_string(status) + ")");
    return framebuffer;
}

} // namespace

void RenderTargets::configure(int width, int height, int samples) {
    if (width == width_ && height == height_ && samples == samples_) return;
    resolved_colour_ = make_renderbuffer(width, height, 1, GL_RGBA8);
    resolved_depth_ = make_renderbuffer(width, height, 1, GL_DEPTH_COMPONENT24);
    resolved_framebuffer_ = make_framebuffer(resolved_colour_, resolved_depth_);
    if (samples > 1) {
        multisample_colour_ = make_renderbuffer(width, height, samples, GL_RGBA8);
        multisample_depth_ = make_renderbuffer(width, height, samples, GL_DEPTH_COMPONENT24);
        multisample_framebuffer_ = make_framebuffer(multisample_colour_, multisample_depth_);
    } else {
        multisample_framebuffer_ = {};
        multisample_colour_ = {};
        multisample_depth_ = {};
    }
    width_ = width, height_ = height, samples_ = samples;
}

void RenderTargets::bind_scene() const {
    const GlHandle& target = samples_ > 1 ? multisample_framebuffer_ : resolved_framebuffer_;
    glBindFramebuffer(GL_FRAMEBUFFER, target.id());
    glViewport(0, 0, width_, height_);
}

void RenderTargets::resolve() const {
    if (samples_ > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, multisample_framebuffer_.id());
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_framebuffer_.id());
        glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, resolved_framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

void RenderTargets::read_back(Image& image, std::vector<std::uint8_t>& staging) const {
    const std::size_t row = static_cast<std::size_t>(width_) * 3;
    staging.resize(row * height_);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved_framebuffer_.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, staging.data());
    // OpenGL's first row is the bottom one.
    image.width = width_, image.height = height_;
    image.rgb.resize(staging.size());
    for (int y = 0; y < height_; ++y)
        std::memcpy(image.rgb.data() + row * y, staging.data() + row * (height_ - 1 - y), row);
}

} // namespace hmps::render
