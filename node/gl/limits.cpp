#include "node/gl/limits.hpp"

#include <epoxy/gl.h>

#include "core/host_memory.hpp"

namespace cl::gl {

namespace {

// GL_NVX_gpu_memory_info and GL_ATI_meminfo (values in KiB); epoxy knows the extensions but not
// every token.
constexpr GLenum kNvxTotalAvailable = 0x9048;
constexpr GLenum kNvxCurrentAvailable = 0x9049;
constexpr GLenum kAtiTextureFree = 0x87FC;

int integer(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

bool isSoftware(const ContextInfo& info) {
  return info.deviceExtensions.find("EGL_MESA_device_software") != std::string::npos ||
         info.renderer.find("llvmpipe") != std::string::npos ||
         info.renderer.find("softpipe") != std::string::npos;
}

}  // namespace

Limits queryLimits(const ContextInfo& info) {
  Limits l;
  l.maxTexture2D = integer(GL_MAX_TEXTURE_SIZE);
  l.maxTexture3D = integer(GL_MAX_3D_TEXTURE_SIZE);
  l.maxFramebufferWidth = integer(GL_MAX_FRAMEBUFFER_WIDTH);
  l.maxFramebufferHeight = integer(GL_MAX_FRAMEBUFFER_HEIGHT);
  GLint viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  l.maxViewportWidth = viewport[0];
  l.maxViewportHeight = viewport[1];
  l.software = isSoftware(info);
  if (l.software) {
    l.memory = availableHostMemory();
    l.memorySource = "host memory";
  } else if (epoxy_has_gl_extension("GL_NVX_gpu_memory_info")) {
    l.memory = std::int64_t{integer(kNvxCurrentAvailable)} * 1024;
    l.memoryTotal = std::int64_t{integer(kNvxTotalAvailable)} * 1024;
    l.memorySource = "GL_NVX_gpu_memory_info";
  } else if (epoxy_has_gl_extension("GL_ATI_meminfo")) {
    GLint free[4] = {0, 0, 0, 0};
    glGetIntegerv(kAtiTextureFree, free);
    l.memory = std::int64_t{free[0]} * 1024;
    l.memorySource = "GL_ATI_meminfo";
  }
  while (glGetError() != GL_NO_ERROR) {
  }  // a token the driver does not know leaves an error, not a value
  return l;
}

}  // namespace cl::gl
