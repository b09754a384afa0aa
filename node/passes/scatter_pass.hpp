#pragma once
// Pass 4c: light shafts (thesis 1.2) — the sun's single scattering in a homogeneous medium
// marched per pixel against the shadow map with interleaved step offsets
// (shaders/scatter/scatter.comp), then the geometry-aware gather that merges the pattern and puts
// the medium in front of the lit surfaces (shaders/scatter/scatter_gather.comp).
#include "core/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/passes/scatter_params.hpp"

namespace cl {

struct ScatterInputs {
  GLuint viewDepth, shadowMap;
  GLuint color;  // the lighting pass's colour of the region (region-local), updated in place
};

class ScatterPass {
 public:
  ScatterPass(const FogSettings& settings, int width, int height);
  // `glRegion` in window coordinates; the depth must be valid on it grown by the gather radius.
  void render(const ScatterInputs& in, const Region& glRegion);
  // The region's in-scattered radiance (region-local RGBA32F), after render().
  [[nodiscard]] GLuint scatter() const { return gathered_.id(); }
  [[nodiscard]] const FogSettings& settings() const { return settings_; }

 private:
  FogSettings settings_;
  int width_, height_;
  gl::Buffer params_;
  gl::Program march_, gather_;
  gl::Texture raw_, gathered_;
  int regionWidth_ = 0, regionHeight_ = 0;
};

}  // namespace cl
