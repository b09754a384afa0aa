#include "node/passes/ao_pass.hpp"

#include <string>

#include "node/gl/check.hpp"

namespace cl {

AoPass::AoPass(const AoSettings& settings, int width, int height)
    : settings_(settings),
      width_(width),
      height_(height),
      params_(gl::Buffer::create()),
      ao_(gl::Program::compute("ao/ao.comp",
                               {{"AO_METHOD", std::to_string(static_cast<int>(settings.method))}})),
      blur_(gl::Program::compute("ao/ao_blur.comp")),
      raw_(gl::makeTexture2D(GL_R32F, width, height)),
      blurred_(gl::makeTexture2D(GL_R32F, width, height)) {
  const AoBlock block = aoBlock(settings, height);
  glNamedBufferStorage(params_.id(), sizeof(AoBlock), &block, 0);
  gl::checkGl("creating the AO pass");
}

GLuint AoPass::obscurance() const {
  return settings_.blurRadius > 0 ? blurred_.id() : raw_.id();
}

void AoPass::render(const AoInputs& in, const Region& glRegion) {
  if (glRegion.empty() || settings_.method == AoMethod::kOff) return;
  glBindBufferBase(GL_UNIFORM_BUFFER, kAoParamsBinding, params_.id());
  glBindTextureUnit(0, in.viewDepth);
  glBindTextureUnit(1, in.normal);
  if (settings_.readsSecondLayer()) glBindTextureUnit(2, in.backDepth);
  // The blur reads the raw obscurance up to its radius around the region.
  glBindImageTexture(0, raw_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
  ao_.dispatchOver(glRegion.grownWithin(settings_.blurRadius, width_, height_));
  if (settings_.blurRadius > 0) {
    glBindTextureUnit(2, raw_.id());
    glBindImageTexture(0, blurred_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    blur_.dispatchOver(glRegion);
  }
  for (GLuint unit = 0; unit < 3; ++unit) glBindTextureUnit(unit, 0);
  gl::checkGl("AO pass");
}

}  // namespace cl
