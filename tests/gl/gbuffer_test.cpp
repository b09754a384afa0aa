// The G-buffer against geometry: the view depth of a known plane, pixel by pixel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "node/config/config.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/scene.hpp"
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

// The second layer's scenes: the camera at the origin looking down −z, a box 2 m deep whose front
// face is 4 m before it, and what `behind` adds.
Config boxBefore(const char* behind, const char* name) {
  return parseConfig(std::string(R"(
    [image]
    width = 40
    height = 30
    [camera]
    position = [0.0, 0.0, 0.0]
    look_at = [0.0, 0.0, -1.0]
    fov_y = 40.0
    [[object]]
    type = "box"
    size = [2.0, 2.0, 2.0]
    translate = [0.0, 0.0, -5.0]
  )") + behind,
                     name);
}

// A one-float layer's values over the whole frame, rows from the top (a layer draw's input).
std::vector<float> layerOf(const compositor::Fragment& f) {
  std::vector<float> out;
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x) out.push_back(f.get(x, y, 0));
  return out;
}

TEST(GBuffer, SecondLayerIsWhereTheSolidEnds) {
  // A box 2 m deep whose front face is 4 m before the camera, in front of a wall 10 m away (a
  // one-sided plane facing the camera): on the pixels that see the box the second layer's back
  // faces are where the pixel's ray leaves it — its far face at view depth 6, or a side face near
  // the edges — and its next surface is the wall, at view depth 10; on the wall's pixels both are
  // nothing (+inf): nothing behind the wall faces away, or faces the eye.
  const Config config = boxBefore(R"(
    [[object]]
    type = "plane"
    width = 100.0
    depth = 100.0
    rotate = [90.0, 0.0, 0.0]
    translate = [0.0, 0.0, -10.0]
  )",
                                  "box.toml");
  const Scene scene = buildScene(config);
  Renderer renderer(config, scene, scene.bounds);
  const compositor::Fragment front = renderer.renderGBufferFragment();
  const compositor::Fragment back = renderer.renderBackLayerFragment();
  const compositor::Fragment next = renderer.renderNextLayerFragment(layerOf(front));
  ASSERT_EQ(back.layout(), backLayerLayout());
  ASSERT_EQ(next.layout(), backLayerLayout());
  int box = 0, wall = 0;
  for (int y = 0; y < back.height(); ++y)
    for (int x = 0; x < back.width(); ++x) {
      const float z = front.get(x, y, 0), b = back.get(x, y, 0), n = next.get(x, y, 0);
      if (std::abs(z - 4.0f) < 1e-3f) {
        // The ray at view depth t is t·r (r.z = −1): it leaves |x| ≤ 1, |y| ≤ 1 or z ≥ −6 first.
        const glm::dvec3 r = testing::pixelRay(config, x, y);
        const double exit = std::min(
            {6.0, 1.0 / std::max(std::abs(r.x), 1e-9), 1.0 / std::max(std::abs(r.y), 1e-9)});
        EXPECT_NEAR(b, exit, exit * 1e-5) << x << ", " << y;
        EXPECT_NEAR(n, 10.0f, 1e-4f) << x << ", " << y;
        ++box;
      } else {
        EXPECT_NEAR(z, 10.0f, 1e-4f) << x << ", " << y;
        EXPECT_TRUE(std::isinf(b)) << x << ", " << y << ": " << b;
        EXPECT_TRUE(std::isinf(n)) << x << ", " << y << ": " << n;
        ++wall;
      }
    }
  EXPECT_GT(box, 100);
  EXPECT_GT(wall, 100);
}

TEST(GBuffer, SecondLayerIsWhereTheNextSolidEnds) {
  // The box of the test above, 4 to 6 m before the camera, in front of a block 6 m wide that
  // fills view depths 8 to 11: on the pixels that see the box its next surface is the block's
  // front face (8) and the next solid ends at the block's far face (11, where the pixel's ray
  // leaves it: the block is wider than the box's footprint at that depth); on the block's own
  // pixels it ends where their ray leaves the block, and nothing lies beyond.
  const Config config = boxBefore(R"(
    [[object]]
    type = "box"
    size = [6.0, 6.0, 3.0]
    translate = [0.0, 0.0, -9.5]
  )",
                                  "boxes.toml");
  const Scene scene = buildScene(config);
  Renderer renderer(config, scene, scene.bounds);
  const compositor::Fragment front = renderer.renderGBufferFragment();
  const compositor::Fragment back = renderer.renderBackLayerFragment();
  const compositor::Fragment next = renderer.renderNextLayerFragment(layerOf(front));
  const compositor::Fragment nextBack = renderer.renderNextBackLayerFragment(layerOf(next));
  ASSERT_EQ(nextBack.layout(), backLayerLayout());
  int box = 0, block = 0;
  for (int y = 0; y < front.height(); ++y)
    for (int x = 0; x < front.width(); ++x) {
      const float z = front.get(x, y, 0), b = back.get(x, y, 0), n = next.get(x, y, 0),
                  e = nextBack.get(x, y, 0);
      const glm::dvec3 r = testing::pixelRay(config, x, y);
      auto exit = [&](double depth, double half) {
        return std::min(
            {depth, half / std::max(std::abs(r.x), 1e-9), half / std::max(std::abs(r.y), 1e-9)});
      };
      if (std::abs(z - 4.0f) < 1e-3f) {
        EXPECT_NEAR(b, exit(6.0, 1.0), 1e-4) << x << ", " << y;
        EXPECT_NEAR(n, 8.0f, 1e-4f) << x << ", " << y;
        EXPECT_NEAR(e, 11.0f, 1e-4f) << x << ", " << y;
        ++box;
      } else if (std::abs(z - 8.0f) < 1e-3f) {
        EXPECT_NEAR(b, exit(11.0, 3.0), 1e-4) << x << ", " << y;
        EXPECT_TRUE(std::isinf(n)) << x << ", " << y << ": " << n;
        EXPECT_TRUE(std::isinf(e)) << x << ", " << y << ": " << e;
        ++block;
      }
    }
  EXPECT_GT(box, 100);
  EXPECT_GT(block, 100);
}

}  // namespace
}  // namespace cl
