#pragma once
// Texture regions to host memory through one pixel buffer object: every copy is queued on the
// GPU, then a single fence is waited on and the buffer mapped once (asynchronous read-back).
#include <span>
#include <vector>

#include <epoxy/gl.h>

#include "mpi/region.hpp"

namespace cl::gl {

struct ReadRequest {
  GLuint texture = 0;
  Region glRegion;     // in the texture's texel coordinates (origin bottom-left)
  int components = 4;  // 1 (GL_RED) or 4 (GL_RGBA), read as float
};

// One float vector per request, rows bottom to top as GL stores them.
[[nodiscard]] std::vector<std::vector<float>> readTextures(std::span<const ReadRequest> requests);

}  // namespace cl::gl
