#pragma once
// Post-processing of the gathered HDR frame on the root (thesis 1.1): the depth of field — a
// thin-lens circle of confusion from depth and an importance-sampled (or full) disk gather —,
// bloom — bright pass and a separable Gaussian sampled by the configured method — and Reinhard's
// tone mapping on the log-average luminance of the whole frame. It runs once on the gathered image
// rather than on every rank's band: the bloom's 3σ reach (96 pixels at σ = 32) would need a halo as
// tall as a band at 4 ranks and 450 rows, moving as many bytes as the gather that happens anyway;
// only the log-average is a reduction over the ranks (node/log_average.hpp).
#include "compositor/image.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/passes/post_params.hpp"

namespace cl {

class PostPass {
 public:
  PostPass(const BloomSettings& bloom, const TonemapSettings& tonemap, int width, int height,
           const DofSettings& dof = {}, float fovYDegrees = 50.0f);
  // `hdr` the frame (rows from the top; R, G, B its first channels, and Z for the depth of
  // field); returns the display-referred
  // linear R, G, B (before the sRGB encoding), rows from the top.
  [[nodiscard]] compositor::Image run(const compositor::Image& hdr, double logAverage);
  // The camera's vertical field of view for the next frames (a sequence's keyframes change it).
  void setFieldOfView(float fovYDegrees) { fovY_ = fovYDegrees; }
  // The bloom's blur alone on an RGB image (for tests and bench/post): one separable pass each way.
  [[nodiscard]] compositor::Image blur(const compositor::Image& rgb);
  [[nodiscard]] const FilterKernel& kernel() const { return kernel_; }
  // The depth of field alone on a frame with a Z channel, linear colour out (tests, bench/post).
  [[nodiscard]] compositor::Image depthOfField(const compositor::Image& frame);
  [[nodiscard]] int dofFetches() const;

 private:
  void upload(const compositor::Image& image, GLuint texture) const;
  [[nodiscard]] compositor::Image download(GLuint texture) const;
  void blurInto(GLuint source, GLuint target);

  void setParameters(double logAverage);
  void runDof();

  BloomSettings bloom_;
  TonemapSettings tonemap_;
  DofSettings dof_;
  float fovY_;
  int width_, height_;
  FilterKernel kernel_;
  gl::Buffer params_, taps_, dofTaps_;
  gl::Program bright_, blur_, compose_, dofProgram_;
  gl::Texture hdr_, a_, b_, display_, focused_;
};

}  // namespace cl
