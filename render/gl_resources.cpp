#include "gl_resources.hpp"

#include "offscreen_context.hpp"

#include <string>
#include <utility>

namespace hmps::render {

namespace {

GLuint generate(GlKind kind) {
    GLuint id = 0;
    switch (kind) {
    case GlKind::buffer:
        glGenBuffers(1, &id);
        break;
    case GlKind::vertex_array:
        glGenVertexArrays(1, &id);
        break;
    case GlKind::texture:
        glGenTextures(1, &id);
        break;
    case GlKind::renderbuffer:
        glGenRenderbuffers(1, &id);
        break;
    case GlKind::framebuffer:
        glGenFramebuffers(1, &id);
        break;
    case GlKind::program:
        id = glCreateProgram();
        break;
    }
    if (id == 0) throw RenderError("OpenGL could not create an object (out of memory?)");
    return id;
}

std::string first_line(std::string log) {
    const auto end = log.find_first_of("\r\n");
    if (end != std::string::npos) log.resize(end);
    return log;
}

GLuint compile_shader(const char* program_name, GLenum stage, const char* source) {
    const GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(length > 0 ? length : 1, '\0');
        glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
        glDeleteShader(shader);
        throw RenderError(std::string(program_name) +
                          (stage == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                          " shader does not compile: " + first_line(log.c_str()));
    }
    return shader;
}

} // namespace

GlHandle::GlHandle(GlKind kind) : kind_(kind), id_(generate(kind)) {}

GlHandle::~GlHandle() {
    release();
}

GlHandle::GlHandle(GlHandle&& other) noexcept
    : kind_(other.kind_), id_(std::exchange(other.id_, 0)) {}

GlHandle& GlHandle::operator=(GlHandle&& other) noexcept {
    if (this != &other) {
        release();
        kind_ = other.kind_;
        id_ = std::exchange(other.id_, 0);
    }
    return *this;
}

void GlHandle::release() {
    if (id_ == 0) return;
    switch (kind_) {
    case GlKind::buffer:
        glDeleteBuffers(1, &id_);
        break;
    case GlKind::vertex_array:
        glDeleteVertexArrays(1, &id_);
        break;
    case GlKind::texture:
        glDeleteTextures(1, &id_);
        break;
    case GlKind::renderbuffer:
        glDeleteRenderbuffers(1, &id_);
        break;
    case GlKind::framebuffer:
        glDeleteFramebuffers(1, &id_);
        break;
    case GlKind::program:
        glDeleteProgram(id_);
        break;
    }
    id_ = 0;
}

void StreamingBuffer::upload(const void* data, std::size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer_.id());
    if (bytes > capacity_) {
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_DYNAMIC_DRAW);
        capacity_ = bytes;
    } else if (bytes > 0) {
        glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
    }
}

GlHandle link_program(const char* name, const char* vertex_source, const char* fragment_source) {
    const GLuint vertex = compile_shader(name, GL_VERTEX_SHADER, vertex_source);
    GLuint fragment = 0;
    try {
        fragment = compile_shader(name, GL_FRAGMENT_SHADER, fragment_source);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    GlHandle program(GlKind::program);
    glAttachShader(program.id(), vertex);
    glAttachShader(program.id(), fragment);
    glLinkProgram(program.id());
    // Flagged for deletion now, freed with the program.
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
        std::string log(length > 0 ? length : 1, '\0');
        glGetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
        throw RenderError(std::string(name) + " shaders do not link: " + first_line(log.c_str()));
    }
    return program;
}

GLint uniform_location(const GlHandle& program, const char* name) {
    const GLint location = glGetUniformLocation(program.id(), name);
    if (location < 0) throw RenderError(std::string("shader uniform '") + name + "' not found");
    return location;
}

void bind_position_attribute(const GlHandle& vertex_array, const StreamingBuffer& buffer) {
    glBindVertexArray(vertex_array.id());
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindVertexArray(0);
}

} // namespace hmps::render
