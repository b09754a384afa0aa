// Light shafts (thesis 1.2) against the closed forms of a homogeneous medium, and interleaved
// sampling against the dense march it approximates.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "node/config/config.hpp"
#include "node/reference/image_metrics.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

// A camera 2 m above a ground plane looking at the horizon; the sun high behind it. Nothing but
// the ground: every point of the air above it is in sunlight.
constexpr const char* kOpenGround = R"(
  [image]
  width = 120
  height = 80
  [camera]
  position = [0.0, 2.0, 0.0]
  look_at = [0.0, 1.2, -10.0]
  fov_y = 60.0
  [sun]
  direction = [0.2, 0.9, 0.4]
  color = [2.0, 3.0, 4.0]
  [ao]
  method = "off"
  [[object]]
  type = "plane"
  width = 400.0
  depth = 400.0
)";

TEST(LightShafts, ZeroScatteringAddsNothing) {
  // No scattering and no absorption: the medium is vacuum, the image must equal the one without
  // fog bit for bit, and the scatter AOV must be 0.
  const compositor::Image without = testing::renderConfig(parseConfig(kOpenGround, "g.toml"));
  const compositor::Image vacuum = testing::renderConfig(parseConfig(
      kOpenGround, "g.toml", {"fog.enabled=true", "fog.scattering=0", "fog.absorption=0"}));
  for (int y = 0; y < without.height(); ++y)
    for (int x = 0; x < without.width(); ++x) {
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(vacuum.at(x, y, c), without.at(x, y, c)) << x << "," << y;
      for (const char* ch : {"scatter.R", "scatter.G", "scatter.B"})
        ASSERT_EQ(vacuum.at(x, y, vacuum.channelIndex(ch)), 0.0f);
    }
  // Absorption alone dims the surfaces (and the sky, over the 60 m where open rays stop) by
  // exactly T = exp(−σ_a s) and still scatters nothing.
  const compositor::Image absorbing = testing::renderConfig(parseConfig(
      kOpenGround, "g.toml", {"fog.enabled=true", "fog.scattering=0", "fog.absorption=0.05"}));
  const Config plain = parseConfig(kOpenGround, "g.toml");
  double worst = 0.0;
  for (int y = 0; y < absorbing.height(); ++y)
    for (int x = 0; x < absorbing.width(); ++x) {
      const float z = without.at(x, y, 4);
      const double metres =
          std::isfinite(z) ? z * glm::length(testing::pixelRay(plain, x, y)) : 60.0;
      const double expected = without.at(x, y, 1) * std::exp(-0.05 * metres);
      worst = std::max(worst, std::abs(absorbing.at(x, y, 1) - expected) / expected);
      ASSERT_EQ(absorbing.at(x, y, absorbing.channelIndex("scatter.G")), 0.0f);
    }
  EXPECT_LT(worst, 1e-5);
}

TEST(LightShafts, FullyLitMediumMatchesTheClosedForm) {
  // V ≡ 1: L_s = σ_s p(θ) E (1 − e^{−σ_t s}) / σ_t, s the distance to the ground (or the 60 m
  // where open rays stop). 256 steps, no interleaving: the midpoint rule's error is below 1e-4
  // here; the last step ends half a step above the ground, where the shadow map's bias keeps it
  // lit. Bound: 0.5 % per pixel.
  const Config config =
      parseConfig(kOpenGround, "g.toml",
                  {"fog.enabled=true", "fog.scattering=[0.02, 0.03, 0.04]", "fog.absorption=0.01",
                   "fog.g=0.3", "fog.steps=256", "fog.interleave=1", "fog.max_distance=60"});
  const compositor::Image image = testing::renderConfig(config);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.2, 0.9, 0.4));
  const double g = 0.3, E[3] = {2.0, 3.0, 4.0}, sigmaS[3] = {0.02, 0.03, 0.04};
  double worst = 0.0;
  int checked = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const glm::dvec3 ray = testing::pixelRay(config, x, y);
      const float z = image.at(x, y, 4);
      const double s = std::isfinite(z) ? z * glm::length(ray) : 60.0;
      const double cosTheta = glm::dot(sun, glm::normalize(ray));
      const double d = 1.0 + g * g - 2.0 * g * cosTheta;
      const double phase = (1.0 - g * g) / (4.0 * 3.14159265358979 * d * std::sqrt(d));
      for (int c = 0; c < 3; ++c) {
        const double sigmaT = sigmaS[c] + 0.01;
        const double expected = sigmaS[c] * phase * E[c] * (1.0 - std::exp(-sigmaT * s)) / sigmaT;
        const double got = image.at(x, y, image.channelIndex("scatter.R") + c);
        worst = std::max(worst, std::abs(got - expected) / expected);
      }
      ++checked;
    }
  std::printf("fully lit medium: worst relative error %.2e over %d pixels\n", worst, checked);
  EXPECT_LT(worst, 5e-3);
}

TEST(LightShafts, InterleavingBeatsThePlainMarchAtEqualSteps) {
  // Thesis 1.2: with 8 steps a pixel, a 4×4 pattern of offsets and the geometry-aware gather come
  // closer to the dense march (512 steps, no interleaving) than 8 plain steps do, on the default
  // scene's shafts.
  const std::string text = defaultConfigText();
  auto render = [&](int steps, int n, bool gather) {
    return testing::renderConfig(
        parseConfig(text, kDefaultConfigName,
                    {"image.width=320", "image.height=180", "ao.method=\"off\"",
                     "fog.steps=" + std::to_string(steps), "fog.interleave=" + std::to_string(n),
                     std::string("fog.gather=") + (gather ? "true" : "false")}));
  };
  const compositor::Image dense = render(512, 1, false);
  const compositor::Image plain = render(8, 1, false);
  const compositor::Image interleaved = render(8, 4, true);
  const double errors[2] = {rmse(plain, dense, {"scatter.R", "scatter.G", "scatter.B"}),
                            rmse(interleaved, dense, {"scatter.R", "scatter.G", "scatter.B"})};
  std::printf("8 steps: RMSE against 512 steps: plain %.5f, 4x4 interleaved + gather %.5f\n",
              errors[0], errors[1]);
  EXPECT_LT(errors[1], errors[0]);
}

}  // namespace
}  // namespace cl
