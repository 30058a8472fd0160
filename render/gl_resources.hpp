// Owning handles for OpenGL objects (deleted with their owner, like a unique_ptr) and the
// shader program builder. Every call needs the renderer's context to be current.
#pragma once

#include "gl.hpp"

#include <cstddef>

namespace hmps::render {

enum class GlKind { buffer, vertex_array, texture, renderbuffer, framebuffer, program };

class GlHandle {
  public:
    GlHandle() = default;
    explicit GlHandle(GlKind kind); // generates a fresh object of that kind
    ~GlHandle();
    GlHandle(GlHandle&& other) noexcept;
    GlHandle& operator=(GlHandle&& other) noexcept;
    GlHandle(const GlHandle&) = delete;
    GlHandle& operator=(const GlHandle&) = delete;

    GLuint id() const { return id_; }

  private:
    void release();

    GlKind kind_ = GlKind::buffer;
    GLuint id_ = 0;
};

// A vertex buffer refilled every frame: storage is allocated only when the data outgrows it,
// then overwritten in place, so steady frames allocate nothing in the driver either.
class StreamingBuffer {
  public:
    StreamingBuffer() : buffer_(GlKind::buffer) {}
    GLuint id() const { return buffer_.id(); }
    // Binds the buffer to GL_ARRAY_BUFFER and fills its first bytes.
    void upload(const void* data, std::size_t bytes);

  private:
    GlHandle buffer_;
    std::size_t capacity_ = 0;
};

// Makes attribute 0 of the vertex array read tightly packed 3-float positions from the buffer.
void bind_position_attribute(const GlHandle& vertex_array, const StreamingBuffer& buffer);

// Compiles and links a vertex and a fragment shader; throws RenderError naming the program
// and quoting the first line of the compiler's log.
GlHandle link_program(const char* name, const char* vertex_source, const char* fragment_source);

// Location of a uniform the program must have; throws RenderError when it is missing, which
// catches a renamed or optimised-away uniform at start-up rather than as a silent no-op.
GLint uniform_location(const GlHandle& program, const char* name);

} // namespace hmps::render
