#pragma once
// Pass 4a: screen-space obscurance on the G-buffer (shaders/ao/ao.comp, the method a #define),
// then the depth- and normal-aware blur (shaders/ao/ao_blur.comp). Both write full-frame R32F
// textures at window coordinates, so a region reads its neighbours' G-buffer texels (the halo)
// exactly where one rank would.
#include "core/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/passes/ao_params.hpp"

namespace cl {

struct AoInputs {
  GLuint viewDepth, normal;
  GLuint backDepth = 0;  // the second depth layer (read where settings.readsSecondLayer())
};

class AoPass {
 public:
  AoPass(const AoSettings& settings, int width, int height);
  // The obscurance of `glRegion` (window coordinates) into obscurance(). The G-buffer must be
  // valid on the region grown by settings.halo(height) (clipped to the image).
  void render(const AoInputs& in, const Region& glRegion);
  [[nodiscard]] GLuint obscurance() const;
  [[nodiscard]] const AoSettings& settings() const { return settings_; }

 private:
  AoSettings settings_;
  int width_, height_;
  gl::Buffer params_;
  gl::Program ao_, blur_;
  gl::Texture raw_, blurred_;
};

}  // namespace cl
