#pragma once
// Pass 2: the G-buffer of the rank's geometry — view depth (R32F, 0 where nothing was hit),
// world normal and albedo (RGBA16F) — at the full image size; and, for the ambient pass's second
// layer (RGBA32F, 0 where there is none), three more draws of the same geometry, the nearest
// fragment winning in each: R, the view depth of the nearest surface seen from behind (the
// shading normal facing away from the eye) — where the solid the first layer shows ends; G, the
// view depth of the nearest surface seen from the front beyond the first layer's depth (a texture
// given: the whole scene's first layer) — where the next solid begins; B, the nearest surface
// seen from behind beyond G (a texture given: the whole scene's G) — where the next solid ends.
// Depth tests, so minima: ranks that each draw a part of the scene (brick mode) give the whole
// scene's layer by the depth operator.
// Only the scissor region is rasterised: every rank uses the one full-frame projection, so a
// pixel's values do not depend on which rank renders it (the tile-mode invariant, bit for bit).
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
  // The second layer's back faces of `glRegion` into backDepth()'s R.
  void renderBackLayer(const GpuScene& scene, const Region& glRegion);
  // Its next surfaces beyond `firstLayer` (an R32F view depth, 0: none) into backDepth()'s G and
  // nextDepth().
  void renderNextLayer(const GpuScene& scene, const Region& glRegion, GLuint firstLayer);
  // Where the next solids end, beyond nextDepth() (as the next draw left it, or uploaded), into
  // backDepth()'s B.
  void renderNextBackLayer(const GpuScene& scene, const Region& glRegion);

  [[nodiscard]] GLuint viewDepth() const { return viewDepth_.id(); }
  [[nodiscard]] GLuint normal() const { return normal_.id(); }
  [[nodiscard]] GLuint albedo() const { return albedo_.id(); }
  [[nodiscard]] GLuint backDepth() const { return backDepth_.id(); }
  [[nodiscard]] GLuint nextDepth() const { return nextDepth_.id(); }  // R32F, the next surfaces

 private:
  enum class Layer { kFirst = 0, kBack = 1, kNext = 2, kNextBack = 3 };  // gbuffer.frag's backLayer
  // The geometry into the G-buffer's targets, or into a channel of the second layer's.
  void draw(const GpuScene& scene, const Region& glRegion, Layer layer, GLuint firstLayer);

  int width_, height_;
  gl::Texture viewDepth_, normal_, albedo_, depthBuffer_, backDepth_, nextDepth_;
  gl::Framebuffer framebuffer_, backFramebuffer_;
  gl::Program program_;
};

}  // namespace cl
