#pragma once
// Pass 2: the G-buffer of the rank's geometry — view depth (R32F, 0 where nothing was hit),
// world normal and albedo (RGBA16F) — at the full image size; and, for the ambient pass's second
// layer, the view depth of the nearest surface seen from behind (R32F, 0 where there is none): a
// second draw of the same geometry that keeps only fragments whose shading normal faces away from
// the eye, the nearest winning. A depth test, so a minimum: ranks that each draw a part of the
// scene (brick mode) give the whole scene's layer by the depth operator. Only the scissor region is
// rasterised: every rank uses the one full-frame projection, so a pixel's values do not depend
// on which rank renders it (the tile-mode invariant, bit for bit).
#include "core/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/gpu/gpu_scene.hpp"

namespace cl {

class GBufferPass {
 public:
  GBufferPass(int width, int height);
  // `glRegion` in GL window coordinates (origin bottom-left).
  void render(const GpuScene& scene, const Region& glRegion);
  // The second layer of `glRegion` into backDepth().
  void renderBackLayer(const GpuScene& scene, const Region& glRegion);

  [[nodiscard]] GLuint viewDepth() const { return viewDepth_.id(); }
  [[nodiscard]] GLuint normal() const { return normal_.id(); }
  [[nodiscard]] GLuint albedo() const { return albedo_.id(); }
  [[nodiscard]] GLuint backDepth() const { return backDepth_.id(); }

 private:
  // The geometry into the G-buffer's targets, or with `backLayer` into the second layer's.
  void draw(const GpuScene& scene, const Region& glRegion, bool backLayer);

  int width_, height_;
  gl::Texture viewDepth_, normal_, albedo_, depthBuffer_, backDepth_;
  gl::Framebuffer framebuffer_, backFramebuffer_;
  gl::Program program_;
};

}  // namespace cl
