#pragma once
// The scene's triangles on the GPU: one interleaved vertex buffer (position, normal, albedo) and
// one index buffer, drawn in a single call by the shadow and G-buffer passes.
#include "node/gl/objects.hpp"
#include "node/scene/scene.hpp"

namespace cl {

class GpuScene {
 public:
  explicit GpuScene(const Scene& scene);
  void draw() const;

 private:
  gl::VertexArray vao_;
  gl::Buffer vertices_;
  gl::Buffer indices_;
  std::size_t indexCount_ = 0;
};

}  // namespace cl
