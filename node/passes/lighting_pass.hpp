#pragma once
// Pass 4 (for now): deferred sun + sky lighting on the rank's region into an HDR RGBA32F image
// of the region's size. See shaders/lighting.comp for the formula.
#include "mpi/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"

namespace cl {

struct LightingInputs {
  GLuint viewDepth, normal, albedo, shadowMap;
};

class LightingPass {
 public:
  LightingPass();
  // Writes the region (GL window coordinates) into color(), which is (re)sized to it.
  void render(const LightingInputs& in, const Region& glRegion);
  [[nodiscard]] GLuint color() const { return color_.id(); }

 private:
  gl::Program program_;
  gl::Texture color_;
  int width_ = 0, height_ = 0;
};

}  // namespace cl
