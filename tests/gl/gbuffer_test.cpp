// The G-buffer against geometry: the view depth of a known plane, pixel by pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "node/config/config.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

TEST(GBuffer, GroundPlaneDepthIsAnalytic) {
  // A camera 2 m above an infinite-looking ground plane, looking down at 26.6°.
  const Config config = parseConfig(R"(
    [image]
    width = 96
    height = 64
    [camera]
    position = [0.0, 2.0, 0.0]
    look_at = [0.0, 0.0, -4.0]
    fov_y = 60.0
    far = 1000.0
    [[object]]
    type = "plane"
    width = 200.0
    depth = 200.0
  )",
                                    "plane.toml");
  const compositor::Image image = testing::renderConfig(config);
  const int z = image.channelIndex("Z"), ny = image.channelIndex("normal.Y");
  int checked = 0, sky = 0;
  double worst = 0.0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const glm::dvec3 d = testing::pixelRay(config, x, y);
      const float got = image.at(x, y, z);
      if (d.y >= -1e-3) {  // at or above the horizon: nothing within 1000 m
        if (d.y > 1e-3) {
          EXPECT_TRUE(std::isinf(got)) << x << "," << y << ": " << got;
          ++sky;
        }
        continue;
      }
      const double expected = -2.0 / d.y;  // ray parameter = view depth (see pixelRay)
      if (expected > 90.0) continue;       // grazing: beyond the plane's edge
      const double relative = std::abs(got - expected) / expected;
      worst = std::max(worst, relative);
      // float32 interpolation across a 200 m triangle: a few ulps (measured worst 6.2e-7).
      EXPECT_LT(relative, 2e-6) << "pixel " << x << "," << y << ": " << got << " vs " << expected;
      EXPECT_NEAR(image.at(x, y, ny), 1.0f, 1e-3f);
      ++checked;
    }
  EXPECT_GT(checked, image.width() * image.height() / 3);
  EXPECT_GT(sky, 0);
  RecordProperty("worst_relative_depth_error", std::to_string(worst));
  std::printf("worst relative depth error %g over %d pixels\n", worst, checked);
}

TEST(GBuffer, FacingPlaneHasConstantDepth) {
  // A wall 7 m in front of the camera, facing it: view depth 7 at every pixel, normal towards us.
  const Config config = parseConfig(R"(
    [image]
    width = 33
    height = 17
    [camera]
    position = [0.0, 1.0, 5.0]
    look_at = [0.0, 1.0, 0.0]
    [[object]]
    type = "plane"
    width = 100.0
    depth = 100.0
    rotate = [90.0, 0.0, 0.0]
    translate = [0.0, 1.0, -2.0]
  )",
                                    "wall.toml");
  const compositor::Image image = testing::renderConfig(config);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      EXPECT_NEAR(image.at(x, y, image.channelIndex("Z")), 7.0f, 7.0f * 1e-6f);
      EXPECT_NEAR(image.at(x, y, image.channelIndex("normal.Z")), 1.0f, 1e-3f);
    }
}

}  // namespace
}  // namespace cl
