#include "node/passes/gbuffer_pass.hpp"

#include "core/errors.hpp"
#include "node/gl/check.hpp"

namespace cl {

GBufferPass::GBufferPass(int width, int height)
    : width_(width),
      height_(height),
      viewDepth_(gl::makeTexture2D(GL_R32F, width, height)),
      normal_(gl::makeTexture2D(GL_RGBA16F, width, height)),
      albedo_(gl::makeTexture2D(GL_RGBA16F, width, height)),
      depthBuffer_(gl::makeTexture2D(GL_DEPTH_COMPONENT32F, width, height)),
      backDepth_(gl::makeTexture2D(GL_RGBA32F, width, height)),
      nextDepth_(gl::makeTexture2D(GL_R32F, width, height)),
      framebuffer_(gl::Framebuffer::create()),
      backFramebuffer_(gl::Framebuffer::create()),
      program_(gl::Program::graphics("gbuffer.vert", "gbuffer.frag")) {
  const GLuint fb = framebuffer_.id();
  glNamedFramebufferTexture(fb, GL_COLOR_ATTACHMENT0, viewDepth_.id(), 0);
  glNamedFramebufferTexture(fb, GL_COLOR_ATTACHMENT1, normal_.id(), 0);
  glNamedFramebufferTexture(fb, GL_COLOR_ATTACHMENT2, albedo_.id(), 0);
  glNamedFramebufferTexture(fb, GL_DEPTH_ATTACHMENT, depthBuffer_.id(), 0);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glNamedFramebufferDrawBuffers(fb, 3, buffers);
  if (glCheckNamedFramebufferStatus(fb, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("G-buffer framebuffer is incomplete");
  // The second layer: its own colour targets (the layer, and the next surfaces alone as the last
  // draw's input), the same depth buffer (cleared for it).
  const GLuint back = backFramebuffer_.id();
  glNamedFramebufferTexture(back, GL_COLOR_ATTACHMENT0, backDepth_.id(), 0);
  glNamedFramebufferTexture(back, GL_COLOR_ATTACHMENT1, nextDepth_.id(), 0);
  glNamedFramebufferTexture(back, GL_DEPTH_ATTACHMENT, depthBuffer_.id(), 0);
  glNamedFramebufferDrawBuffers(back, 2, buffers);
  if (glCheckNamedFramebufferStatus(back, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("G-buffer second-layer framebuffer is incomplete");
  gl::checkGl("creating the G-buffer pass");
}

namespace {
constexpr GLint kBackLayerLocation = 0;  // gbuffer.frag's backLayer
constexpr GLuint kFirstLayerUnit = 0;    // gbuffer.frag's firstLayer (the layer a draw goes beyond)
}  // namespace

void GBufferPass::draw(const GpuScene& scene, const Region& glRegion, Layer layer,
                       GLuint firstLayer) {
  const GLuint fb = layer == Layer::kFirst ? framebuffer_.id() : backFramebuffer_.id();
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glViewport(0, 0, width_, height_);
  glEnable(GL_SCISSOR_TEST);
  glScissor(glRegion.x, glRegion.y, glRegion.width, glRegion.height);
  // Thin occluders are two-sided; the second layer's facing is the shading normal's, not the
  // winding's.
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  // The second layer's three depths are the channels of one target, each drawn alone; the next
  // surfaces also go to the second target, the last draw's input.
  if (layer != Layer::kFirst) {
    glColorMaski(0, layer == Layer::kBack, layer == Layer::kNext, layer == Layer::kNextBack,
                 GL_FALSE);
    glColorMaski(1, layer == Layer::kNext, GL_FALSE, GL_FALSE, GL_FALSE);
  }
  if (layer == Layer::kNext) glBindTextureUnit(kFirstLayerUnit, firstLayer);
  if (layer == Layer::kNextBack) glBindTextureUnit(kFirstLayerUnit, nextDepth_.id());
  const float zero[4] = {0, 0, 0, 0};
  const float one = 1.0f;
  for (int i = 0; i < (layer == Layer::kFirst ? 3 : 2); ++i)
    glClearNamedFramebufferfv(fb, GL_COLOR, i, zero);  // within the colour masks
  glClearNamedFramebufferfv(fb, GL_DEPTH, 0, &one);
  program_.use();
  glUniform1i(kBackLayerLocation, static_cast<int>(layer));
  scene.draw();
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkGl(layer == Layer::kFirst ? "G-buffer pass" : "G-buffer second layer");
}

void GBufferPass::render(const GpuScene& scene, const Region& glRegion) {
  draw(scene, glRegion, Layer::kFirst, 0);
}

void GBufferPass::renderBackLayer(const GpuScene& scene, const Region& glRegion) {
  draw(scene, glRegion, Layer::kBack, 0);
}

void GBufferPass::renderNextLayer(const GpuScene& scene, const Region& glRegion,
                                  GLuint firstLayer) {
  draw(scene, glRegion, Layer::kNext, firstLayer);
}

void GBufferPass::renderNextBackLayer(const GpuScene& scene, const Region& glRegion) {
  draw(scene, glRegion, Layer::kNextBack, 0);
}

}  // namespace cl
