#pragma once
// RAII owners of GL object names (GL 4.5 direct state access: glCreate*).
#include <epoxy/gl.h>

#include <algorithm>
#include <utility>

namespace cl::gl {

template <class Kind>
class Handle {
 public:
  Handle() = default;
  template <class... Args>
  [[nodiscard]] static Handle create(Args... args) {
    Handle h;
    h.id_ = Kind::create(args...);
    return h;
  }
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  [[nodiscard]] GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Kind::destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct TextureKind {
  static GLuint create(GLenum target) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    return id;
  }
  static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct BufferKind {
  static GLuint create() {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct FramebufferKind {
  static GLuint create() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    return id;
  }
  static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct VertexArrayKind {
  static GLuint create() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    return id;
  }
  static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct ProgramKind {
  static GLuint create() { return glCreateProgram(); }
  static void destroy(GLuint id) { glDeleteProgram(id); }
};
struct ShaderKind {
  static GLuint create(GLenum stage) { return glCreateShader(stage); }
  static void destroy(GLuint id) { glDeleteShader(id); }
};

using Texture = Handle<TextureKind>;
using Buffer = Handle<BufferKind>;
using Framebuffer = Handle<FramebufferKind>;
using VertexArray = Handle<VertexArrayKind>;
using ProgramName = Handle<ProgramKind>;
using ShaderName = Handle<ShaderKind>;

// A 2D texture with storage of one level.
inline Texture makeTexture2D(GLenum internalFormat, int width, int height) {
  Texture t = Texture::create(GL_TEXTURE_2D);
  glTextureStorage2D(t.id(), 1, internalFormat, width, height);
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

// A 3D float texture of one level with one to four channels (R32F … RGBA32F), clamped at its edges,
// `filter` for both minification and magnification; `values` (x fastest, channels interleaved)
// fill it if given.
inline Texture makeTexture3D(int width, int height, int depth, GLenum filter,
                             const float* values = nullptr, int channels = 1) {
  Texture t = Texture::create(GL_TEXTURE_3D);
  constexpr GLenum kInternal[] = {GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F};
  constexpr GLenum kFormat[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
  const int c = std::clamp(channels, 1, 4) - 1;
  glTextureStorage3D(t.id(), 1, kInternal[c], width, height, depth);
  if (values) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(t.id(), 0, 0, 0, 0, width, height, depth, kFormat[c], GL_FLOAT, values);
  }
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, filter);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, filter);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t.id(), wrap, GL_CLAMP_TO_EDGE);
  return t;
}

}  // namespace cl::gl
