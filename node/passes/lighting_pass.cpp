#include "node/passes/lighting_pass.hpp"

#include <string>

#include "node/gl/check.hpp"

namespace cl {

LightingPass::LightingPass(const AoSettings& ao, bool volume)
    : program_(gl::Program::compute("lighting.comp",
                                    {{"AO_ENABLED", ao.method == AoMethod::kOff ? "0" : "1"},
                                     {"AO_TRANSFER", std::to_string(static_cast<int>(ao.transfer))},
                                     {"VOLUME_ENABLED", volume ? "1" : "0"}})) {}

void LightingPass::render(const LightingInputs& in, const Region& glRegion) {
  if (glRegion.empty()) return;
  if (glRegion.width != width_ || glRegion.height != height_) {
    color_ = gl::makeTexture2D(GL_RGBA32F, glRegion.width, glRegion.height);
    aov_ = gl::makeTexture2D(GL_RGBA32F, glRegion.width, glRegion.height);
    width_ = glRegion.width;
    height_ = glRegion.height;
  }
  glBindTextureUnit(0, in.viewDepth);
  glBindTextureUnit(1, in.normal);
  glBindTextureUnit(2, in.albedo);
  glBindTextureUnit(3, in.shadowMap);
  glBindTextureUnit(4, in.obscurance);
  glBindTextureUnit(8, in.volumeLight);
  glBindImageTexture(0, color_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindImageTexture(1, aov_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  program_.dispatchOver(glRegion);
  for (GLuint unit : {0u, 1u, 2u, 3u, 4u, 8u}) glBindTextureUnit(unit, 0);
  gl::checkGl("lighting pass");
}

}  // namespace cl
