#pragma once
// Pass 4b: deferred sun + sky lighting on the rank's region into an HDR RGBA32F image of the
// region's size, the sky through the ambient transfer of the obscurance; beside it the AOVs
// (O, T.rgb); with a volume, the sun is attenuated by its optical depth map. See
// shaders/lighting.comp for the formulas.
#include "core/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/passes/ao_params.hpp"

namespace cl {

struct LightingInputs {
  GLuint viewDepth, normal, albedo, shadowMap;
  GLuint obscurance;   // full-frame R32F; ignored when AO is off
  GLuint volumeLight;  // the volume's light-space optical depth (3D); ignored without a volume,
                       // whose parameters must then be bound
};

class LightingPass {
 public:
  LightingPass(const AoSettings& ao, bool volume);
  // Writes the region (GL window coordinates) into color() and aov(), (re)sized to it.
  void render(const LightingInputs& in, const Region& glRegion);
  [[nodiscard]] GLuint color() const { return color_.id(); }
  [[nodiscard]] GLuint aov() const { return aov_.id(); }

 private:
  gl::Program program_;
  gl::Texture color_, aov_;
  int width_ = 0, height_ = 0;
};

}  // namespace cl
