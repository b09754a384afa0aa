#include "node/passes/shadow_pass.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "node/gl/check.hpp"

namespace cl {

glm::mat4 sunViewProjection(const glm::vec3& sunDirection, const Bounds& bounds) {
  const glm::vec3 centre = bounds.empty() ? glm::vec3(0.0f) : bounds.center();
  const float r = std::max(bounds.radius(), 1e-3f) * 1.01f;
  const glm::vec3 s = glm::normalize(sunDirection);
  const glm::vec3 up = std::abs(s.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::mat4 view = glm::lookAt(centre + 2.0f * r * s, centre, up);
  return glm::ortho(-r, r, -r, r, r, 3.0f * r) * view;
}

ShadowPass::ShadowPass(int size)
    : size_(size),
      depth_(gl::makeTexture2D(GL_DEPTH_COMPONENT32F, size, size)),
      framebuffer_(gl::Framebuffer::create()),
      program_(gl::Program::graphics("shadow.vert", "")) {
  // Hardware depth comparison with bilinear filtering: one fetch = a 2×2 PCF footprint.
  glTextureParameteri(depth_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(depth_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(depth_.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTextureParameteri(depth_.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
  glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_NONE);
  if (glCheckNamedFramebufferStatus(framebuffer_.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("shadow map framebuffer is incomplete");
  gl::checkGl("creating the shadow pass");
}

void ShadowPass::render(const GpuScene& scene) {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glViewport(0, 0, size_, size_);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  const float one = 1.0f;
  glClearNamedFramebufferfv(framebuffer_.id(), GL_DEPTH, 0, &one);
  // Slope-scaled offset against acne on surfaces grazing the sun.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  program_.use();
  scene.draw();
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkGl("shadow pass");
}

std::vector<float> ShadowPass::read() const {
  std::vector<float> depths(static_cast<std::size_t>(size_) * size_);
  glGetTextureImage(depth_.id(), 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                    static_cast<GLsizei>(depths.size() * sizeof(float)), depths.data());
  gl::checkGl("reading the shadow map");
  return depths;
}

void ShadowPass::upload(std::span<const float> depths) {
  CL_CHECK_EQ(depths.size(), static_cast<std::size_t>(size_) * size_);
  glTextureSubImage2D(depth_.id(), 0, 0, 0, size_, size_, GL_DEPTH_COMPONENT, GL_FLOAT,
                      depths.data());
  gl::checkGl("uploading the shadow map");
}

}  // namespace cl
