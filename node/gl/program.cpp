#include "node/gl/program.hpp"

#include <string>
#include <vector>

#include "core/errors.hpp"

namespace cl::gl {

namespace {

ShaderName compile(GLenum stage, std::string_view path, const Defines& defines) {
  const ShaderSource source = loadShader(path, defines);
  ShaderName shader = ShaderName::create(stage);
  const char* text = source.text.c_str();
  glShaderSource(shader.id(), 1, &text, nullptr);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader.id(), GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader.id(), length, nullptr, log.data());
    throw InternalError("compiling shaders/" + std::string(path) + " failed:\n" +
                        annotateShaderLog(log, source.files));
  }
  return shader;
}

void link(GLuint program, const std::string& what) {
  glLinkProgram(program);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    throw InternalError("linking " + what + " failed:\n" + log);
  }
}

}  // namespace

Program Program::graphics(std::string_view vertex, std::string_view fragment,
                          const Defines& defines) {
  Program p;
  p.name_ = ProgramName::create();
  std::vector<ShaderName> shaders;
  shaders.push_back(compile(GL_VERTEX_SHADER, vertex, defines));
  if (!fragment.empty()) shaders.push_back(compile(GL_FRAGMENT_SHADER, fragment, defines));
  for (const auto& s : shaders) glAttachShader(p.id(), s.id());
  link(p.id(), "shaders/" + std::string(vertex) + " + " + std::string(fragment));
  for (const auto& s : shaders) glDetachShader(p.id(), s.id());
  return p;
}

Program Program::compute(std::string_view source, const Defines& defines) {
  Program p;
  p.name_ = ProgramName::create();
  ShaderName shader = compile(GL_COMPUTE_SHADER, source, defines);
  glAttachShader(p.id(), shader.id());
  link(p.id(), "shaders/" + std::string(source));
  glDetachShader(p.id(), shader.id());
  return p;
}

void Program::dispatchOver(const Region& glRegion) const {
  use();
  glUniform4i(0, glRegion.x, glRegion.y, glRegion.width, glRegion.height);
  glDispatchCompute(static_cast<GLuint>((glRegion.width + 7) / 8),
                    static_cast<GLuint>((glRegion.height + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                  GL_PIXEL_BUFFER_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
}

}  // namespace cl::gl
