#pragma once
// Texture regions to host memory through a pixel buffer object: every copy is queued on the GPU,
// then a single fence is waited on and the buffer mapped once (asynchronous read-back). The
// buffer is kept between frames and grown when needed, so steady frames allocate nothing.
#include <epoxy/gl.h>

#include <functional>
#include <span>
#include <vector>

#include "core/region.hpp"
#include "node/gl/objects.hpp"

namespace cl::gl {

struct ReadRequest {
  GLuint texture = 0;
  Region glRegion;     // in the texture's texel coordinates (origin bottom-left)
  int components = 4;  // 1 (GL_RED), 2 (GL_RG) or 4 (GL_RGBA), read as float
};

class PixelReader {
 public:
  // Reads every request; `consume` sees one span of floats per request (rows bottom to top, as GL
  // stores them), valid only during the call.
  void read(std::span<const ReadRequest> requests,
            const std::function<void(std::span<const std::span<const float>>)>& consume);

 private:
  Buffer buffer_;
  std::size_t capacity_ = 0;
};

}  // namespace cl::gl
