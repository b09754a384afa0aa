// The sun's shadow lands where geometry puts it: a cube 1.5–2.5 m above the ground under a sun
// at 45° casts its shadow 1.5–2.5 m towards -x of its footprint.
#include <gtest/gtest.h>

#include <cmath>

#include "node/config/config.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

TEST(Shadow, CubeShadowLandsWhereGeometrySays) {
  // Sky off and E = π·√2 with albedo 1: a lit ground pixel has L = (1/π)·E·cos45° = 1, a
  // shadowed one 0, so the red channel is the sun's visibility.
  const Config config = parseConfig(R"(
    [image]
    width = 160
    height = 160
    [camera]
    position = [-1.0, 12.0, 0.0]
    look_at = [-1.0, 0.0, 0.0]
    up = [0.0, 0.0, -1.0]
    fov_y = 40.0
    [sun]
    direction = [1.0, 1.0, 0.0]
    color = [4.442882938, 4.442882938, 4.442882938]
    shadow_map_size = 2048
    [sky]
    color = [0.0, 0.0, 0.0]
    [[object]]
    type = "plane"
    width = 16.0
    depth = 16.0
    albedo = [1.0, 1.0, 1.0]
    [[object]]
    type = "box"
    size = [1.0, 1.0, 1.0]
    translate = [0.0, 2.0, 0.0]
    albedo = [1.0, 1.0, 1.0]
  )",
                                    "shadow.toml");
  const compositor::Image image = testing::renderConfig(config);
  const double margin = 0.1;  // metres: > PCF footprint + normal offset (≈ 0.05 m here)
  int inside = 0, outside = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const glm::dvec3 d = testing::pixelRay(config, x, y);
      const double t = -12.0 / d.y;
      const glm::dvec3 p = glm::dvec3(-1.0, 12.0, 0.0) + t * d;
      // Only pixels that see the ground (not the cube): depth matches the ground's.
      if (std::abs(image.at(x, y, image.channelIndex("Z")) - t) > 1e-3 * t) continue;
      if (std::abs(p.x) > 7.5 || std::abs(p.z) > 7.5) continue;
      const float visibility = image.at(x, y, 0);
      const bool inShadow =
          p.x > -3.0 + margin && p.x < -1.0 - margin && std::abs(p.z) < 0.5 - margin;
      const bool clear = p.x < -3.0 - margin || p.x > -1.0 + margin || std::abs(p.z) > 0.5 + margin;
      if (inShadow) {
        EXPECT_LT(visibility, 0.01f)
            << "ground point " << p.x << "," << p.z << " should be in shadow";
        ++inside;
      } else if (clear) {
        EXPECT_NEAR(visibility, 1.0f, 0.01f)
            << "ground point " << p.x << "," << p.z << " should be lit";
        ++outside;
      }
    }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 5000);
}

}  // namespace
}  // namespace cl
