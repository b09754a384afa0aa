#include "node/gl/check.hpp"

#include <epoxy/gl.h>

#include <cstdio>
#include <string>

#include "core/errors.hpp"

namespace cl::gl {

void checkGl(const char* where) {
  GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  std::string codes;
  while (error != GL_NO_ERROR) {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "0x%04x ", error);
    codes += buffer;
    error = glGetError();
  }
  throw InternalError(std::string("OpenGL error after ") + where + ": " + codes);
}

}  // namespace cl::gl
