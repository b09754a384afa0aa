// Post-processing (thesis 1.1): the importance-sampled Gaussian against the full kernel, linear
// sampling's exactness, and Reinhard's tone mapping on a constant image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "node/config/config.hpp"
#include "node/frame/log_average.hpp"
#include "node/passes/post_pass.hpp"
#include "node/reference/image_metrics.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

double rgbRmseOf(const compositor::Image& a, const compositor::Image& b) {
  return rmse(a, b, {"R", "G", "B"});
}

// The default scene's exposed HDR colour at 320×180: edges, shafts and flat areas to blur.
const compositor::Image& sceneColour() {
  static const compositor::Image image = testing::renderConfig(parseConfig(
      defaultConfigText(), kDefaultConfigName, {"image.width=320", "image.height=180"}));
  return image;
}

compositor::Image blurred(const compositor::Image& image, float sigma, FilterMethod method) {
  BloomSettings bloom;
  bloom.sigma = sigma;
  bloom.method = method;
  PostPass pass(bloom, TonemapSettings{}, image.width(), image.height());
  return pass.blur(image);
}

TEST(PostFilters, ImportanceSampledGaussianIsCloseWithAQuarterOfTheFetches) {
  // Thesis 1.1: M = ⌊(2⌈3σ⌉ + 1)/4⌋ equal-weight taps at σΦ⁻¹((i + ½)/M), one bilinear fetch
  // each, against the full kernel (every texel within 3σ). Bound: RMSE below 1 % of the image's
  // RMS for σ ≥ 8 (measured 0.17–0.46 %: see bench/post).
  const compositor::Image& image = sceneColour();
  const std::vector<bool> all(static_cast<std::size_t>(image.width()) * image.height(), true);
  // The RMS of the colour itself (R, G, B only: the Z channel is infinite on the sky).
  double rms = 0.0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c) rms += static_cast<double>(image.at(x, y, c)) * image.at(x, y, c);
  rms = std::sqrt(rms / (3.0 * image.width() * image.height()));
  ASSERT_TRUE(std::isfinite(rms) && rms > 0.1) << rms;
  for (float sigma : {8.0f, 16.0f, 32.0f}) {
    const FilterKernel full = gaussianKernel(sigma, FilterMethod::kFull);
    const FilterKernel importance = gaussianKernel(sigma, FilterMethod::kImportance);
    EXPECT_GE(full.fetches, 4 * importance.fetches) << "sigma " << sigma;
    const double error = rgbRmseOf(blurred(image, sigma, FilterMethod::kImportance),
                                   blurred(image, sigma, FilterMethod::kFull));
    std::printf("sigma %.0f: %d fetches (full %d), RMSE %.5f = %.3f %% of the image's RMS\n", sigma,
                importance.fetches, full.fetches, error, 100.0 * error / rms);
    EXPECT_LT(error, 0.01 * rms) << "sigma " << sigma;
  }
}

TEST(PostFilters, LinearSamplingIsTheFullKernelWithHalfTheFetches) {
  // Two texels per bilinear fetch with their exact weights: the same filter, up to the texture
  // unit's interpolation precision.
  const compositor::Image& image = sceneColour();
  for (float sigma : {2.0f, 8.0f, 32.0f}) {
    const FilterKernel full = gaussianKernel(sigma, FilterMethod::kFull);
    const FilterKernel linear = gaussianKernel(sigma, FilterMethod::kLinear);
    EXPECT_LE(linear.fetches, full.fetches / 2 + 1);
    const double error = rgbRmseOf(blurred(image, sigma, FilterMethod::kLinear),
                                   blurred(image, sigma, FilterMethod::kFull));
    std::printf("sigma %.0f: linear %d fetches (full %d), RMSE %.2e\n", sigma, linear.fetches,
                full.fetches, error);
    EXPECT_LT(error, 2e-3) << "sigma " << sigma;
  }
}

TEST(PostFilters, ToneMappingAConstantImageGivesTheKeyValue) {
  // A constant image: its log-average is δ + Y, so the scaled luminance a·Y/Ȳ is the key a (to
  // δ/Y), and the display luminance is Reinhard's a(1 + a/w²)/(1 + a).
  const float value = 0.8f, key = 0.3f, white = 2.0f;
  compositor::Image image(64, 32, {"R", "G", "B"}, value);
  const double average = logAverage(logLuminanceSum(image, 1.0f));
  EXPECT_NEAR(average, value + 1e-4, 1e-6);
  TonemapSettings tonemap;
  tonemap.key = key;
  tonemap.white = white;
  PostPass pass(BloomSettings{}, tonemap, image.width(), image.height());
  const compositor::Image display = pass.run(image, average);
  const double scaled = key * value / average;
  EXPECT_NEAR(scaled, key, 1e-4);
  const double expected = scaled * (1.0 + scaled / (white * white)) / (1.0 + scaled);
  for (int y = 0; y < display.height(); ++y)
    for (int x = 0; x < display.width(); ++x)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(display.at(x, y, c), expected, 1e-6);
}

DofSettings dofSettings(FilterMethod method) {
  DofSettings dof;
  dof.enabled = true;
  dof.focusDistance = 8.0f;
  dof.aperture = 1.0f;  // a wide lens: circles of 6–12 pixels on this 180-row image
  dof.maxRadius = 12.0f;
  dof.method = method;
  return dof;
}

TEST(PostFilters, DepthOfFieldLeavesTheFocusPlaneSharp) {
  // Every pixel at the focus distance: circles of confusion of radius 0, the image unchanged.
  compositor::Image image(48, 32, {"R", "G", "B", "Z"});
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = u(rng);
      image.at(x, y, 3) = 8.0f;
    }
  for (FilterMethod method : {FilterMethod::kImportance, FilterMethod::kFull}) {
    PostPass pass(BloomSettings{}, TonemapSettings{}, image.width(), image.height(),
                  dofSettings(method), 55.0f);
    const compositor::Image out = pass.depthOfField(image);
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(out.at(x, y, c), image.at(x, y, c));
  }
}

TEST(PostFilters, ImportanceSampledDepthOfFieldIsCloseToTheFullGather) {
  // Thesis 1.1 for the lens: M = (texels of the largest disk)/8 area-uniform taps (a colour and a
  // depth fetch each: 4× fewer fetches than the full gather at the largest circle), against the
  // full gather with the same coverage rule, on the default scene focused at 8 m.
  const compositor::Image& image = sceneColour();
  PostPass importance(BloomSettings{}, TonemapSettings{}, image.width(), image.height(),
                      dofSettings(FilterMethod::kImportance), 55.0f);
  PostPass full(BloomSettings{}, TonemapSettings{}, image.width(), image.height(),
                dofSettings(FilterMethod::kFull), 55.0f);
  EXPECT_LE(4 * importance.dofFetches(), full.dofFetches() + 8);
  const compositor::Image a = importance.depthOfField(image), b = full.depthOfField(image);
  double rms = 0.0, changed = 0.0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        rms += static_cast<double>(image.at(x, y, c)) * image.at(x, y, c);
        changed += std::pow(b.at(x, y, c) - image.at(x, y, c), 2);
      }
  const double n = 3.0 * image.width() * image.height();
  rms = std::sqrt(rms / n);
  changed = std::sqrt(changed / n);
  const double error = rgbRmseOf(a, b);
  std::printf(
      "depth of field: %d fetches (full %d); the blur changes the image by RMSE %.4f; "
      "importance vs full RMSE %.5f = %.2f %% of the image's RMS\n",
      importance.dofFetches(), full.dofFetches(), changed, error, 100.0 * error / rms);
  EXPECT_GT(changed, 0.01);  // the test image is visibly out of focus
  EXPECT_LT(error, 0.02 * rms);
  // And small against what the lens does to the image (measured 19 % of it).
  EXPECT_LT(error, 0.25 * changed);
}

}  // namespace
}  // namespace cl
