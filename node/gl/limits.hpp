#pragma once
// What the current GL context can hold: its size limits and the memory it reports. A software
// renderer (llvmpipe) keeps its textures in host memory, so its memory is the host's.
#include <cstdint>
#include <string>

#include "node/gl/egl_context.hpp"

namespace cl::gl {

struct Limits {
  int maxTexture2D = 0;  // GL_MAX_TEXTURE_SIZE
  int maxTexture3D = 0;  // GL_MAX_3D_TEXTURE_SIZE
  int maxFramebufferWidth = 0, maxFramebufferHeight = 0;
  int maxViewportWidth = 0, maxViewportHeight = 0;
  bool software = false;     // textures in host memory (llvmpipe, softpipe)
  std::int64_t memory = -1;  // bytes available to this context now; -1: the GL does not say
  std::int64_t memoryTotal = -1;
  std::string memorySource;  // the extension that reported it, or "host memory"
};

// Queries the current context. `info` tells a software device from a GPU.
[[nodiscard]] Limits queryLimits(const ContextInfo& info);

}  // namespace cl::gl
