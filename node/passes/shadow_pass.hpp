#pragma once
// Pass 1: the sun's shadow map — depth of the scene in an orthographic projection along the sun
// direction, fitted to the scene's bounding sphere.
#include <glm/mat4x4.hpp>

#include <span>
#include <vector>

#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/gpu/gpu_scene.hpp"
#include "node/scene/mesh.hpp"

namespace cl {

// World → light clip space for a sun towards `sunDirection` over the sphere around `bounds`.
[[nodiscard]] glm::mat4 sunViewProjection(const glm::vec3& sunDirection, const Bounds& bounds);

class ShadowPass {
 public:
  explicit ShadowPass(int size);
  void render(const GpuScene& scene);
  [[nodiscard]] GLuint depthTexture() const { return depth_.id(); }
  // The depths as floats (size × size, GL row order), and back: brick mode combines every rank's
  // map with a minimum, which is the map of all their geometry together.
  [[nodiscard]] std::vector<float> read() const;
  void upload(std::span<const float> depths);

 private:
  int size_;
  gl::Texture depth_;
  gl::Framebuffer framebuffer_;
  gl::Program program_;
};

}  // namespace cl
