#include "node/passes/scatter_pass.hpp"

#include "node/gl/check.hpp"

namespace cl {

ScatterPass::ScatterPass(const FogSettings& settings, int width, int height)
    : settings_(settings),
      width_(width),
      height_(height),
      params_(gl::Buffer::create()),
      march_(gl::Program::compute("scatter/scatter.comp")),
      gather_(gl::Program::compute("scatter/scatter_gather.comp")),
      raw_(gl::makeTexture2D(GL_RGBA32F, width, height)) {
  const FogBlock block = fogBlock(settings);
  glNamedBufferStorage(params_.id(), sizeof(FogBlock), &block, 0);
  gl::checkGl("creating the scatter pass");
}

void ScatterPass::render(const ScatterInputs& in, const Region& glRegion) {
  if (glRegion.empty() || !settings_.enabled) return;
  if (glRegion.width != regionWidth_ || glRegion.height != regionHeight_) {
    gathered_ = gl::makeTexture2D(GL_RGBA32F, glRegion.width, glRegion.height);
    regionWidth_ = glRegion.width;
    regionHeight_ = glRegion.height;
  }
  glBindBufferBase(GL_UNIFORM_BUFFER, kFogParamsBinding, params_.id());
  glBindTextureUnit(0, in.viewDepth);
  glBindTextureUnit(3, in.shadowMap);
  // The march covers the region and the gather's reach around it.
  glBindImageTexture(0, raw_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  march_.dispatchOver(glRegion.grownWithin(settings_.gatherRadius(), width_, height_));
  glBindTextureUnit(5, raw_.id());
  glBindImageTexture(0, in.color, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindImageTexture(2, gathered_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  gather_.dispatchOver(glRegion);
  for (GLuint unit : {0u, 3u, 5u}) glBindTextureUnit(unit, 0);
  gl::checkGl("scatter pass");
}

}  // namespace cl
