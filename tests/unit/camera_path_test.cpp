// Camera paths ([sequence]): the orbit and the keyframe spline, and the config's checks.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <glm/geometric.hpp>

#include <string>
#include <vector>

#include "core/errors.hpp"
#include "node/config/config.hpp"
#include "node/scene/camera_path.hpp"

namespace cl {
namespace {

std::string errorOf(const std::string& text) {
  try {
    (void)parseConfig(text, "seq.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraPath, OrbitTurnsAboutUpThroughLookAt) {
  const Config c = parseConfig(
      "[camera]\nposition = [4, 2, 0]\nlook_at = [1, 1, 0]\n[sequence]\nframes = 8\n", "o.toml");
  ASSERT_EQ(c.sequence.frames, 8);
  EXPECT_EQ(c.sequence.path, CameraPath::kOrbit);
  for (int f = 0; f < 8; ++f) {
    const CameraSettings cam = cameraAt(c.camera, c.sequence, f);
    // Same height, same distance from the axis, the look-at kept.
    EXPECT_NEAR(cam.position.y, 2.0f, 1e-5f);
    EXPECT_NEAR(glm::length(glm::vec2(cam.position.x - 1.0f, cam.position.z)), 3.0f, 1e-5f);
    EXPECT_EQ(cam.lookAt, c.camera.lookAt);
    // 45° a frame: frame 2 is a quarter turn (about +y: x → −z).
    if (f == 2) {
      EXPECT_NEAR(cam.position.x, 1.0f, 1e-5f);
      EXPECT_NEAR(cam.position.z, -3.0f, 1e-5f);
    }
  }
  EXPECT_EQ(cameraAt(c.camera, c.sequence, 0).position, c.camera.position);
  // A still is the camera itself.
  const Config still = parseConfig("", "s.toml");
  EXPECT_EQ(still.sequence.frames, 1);
  EXPECT_EQ(cameraAt(still.camera, still.sequence, 0).position, still.camera.position);
}

TEST(CameraPath, KeyframesAreInterpolatedThroughAndHeldOutside) {
  const Config c = parseConfig(R"([sequence]
frames = 31
path = "keyframes"
[[sequence.keyframe]]
frame = 5
position = [0, 1, 10]
look_at = [0, 1, 0]
fov_y = 40
[[sequence.keyframe]]
frame = 15
position = [10, 2, 0]
look_at = [0, 1, 0]
[[sequence.keyframe]]
frame = 25
position = [0, 3, -10]
look_at = [1, 1, 0]
fov_y = 60
)",
                               "k.toml");
  ASSERT_EQ(c.sequence.keyframes.size(), 3u);
  auto at = [&](int f) { return cameraAt(c.camera, c.sequence, f); };
  EXPECT_EQ(at(0).position, glm::vec3(0, 1, 10));  // held before the first
  EXPECT_EQ(at(5).position, glm::vec3(0, 1, 10));
  EXPECT_EQ(at(15).position, glm::vec3(10, 2, 0));  // through every keyframe
  EXPECT_EQ(at(25).position, glm::vec3(0, 3, -10));
  EXPECT_EQ(at(30).lookAt, glm::vec3(1, 1, 0));  // held after the last
  EXPECT_FLOAT_EQ(at(5).fovYDegrees, 40.0f);
  EXPECT_FLOAT_EQ(at(15).fovYDegrees, c.camera.fovYDegrees);  // the camera's when left out
  EXPECT_FLOAT_EQ(at(20).fovYDegrees, 0.5f * (c.camera.fovYDegrees + 60.0f));
  // Between keys the path is continuous: consecutive frames move by less than a key spacing.
  for (int f = 5; f < 25; ++f) EXPECT_LT(glm::length(at(f + 1).position - at(f).position), 3.0f);
  // Uniform Catmull–Rom at the middle of a segment: (−p0 + 9·p1 + 9·p2 − p3) / 16, the first
  // segment's p0 being its own start.
  const glm::vec3 p1(0, 1, 10), p2(10, 2, 0), p3(0, 3, -10);
  const glm::vec3 expected = (-p1 + 9.0f * p1 + 9.0f * p2 - p3) / 16.0f;
  EXPECT_LT(glm::length(at(10).position - expected), 1e-4f);
}

TEST(CameraPath, BadSequencesAreInputErrors) {
  EXPECT_NE(errorOf("[sequence]\nframes = 0\n").find("sequence.frames: 0 is out of range"),
            std::string::npos);
  EXPECT_NE(errorOf("[sequence]\nframes = 3\npath = \"spiral\"\n").find("sequence.path"),
            std::string::npos);
  EXPECT_NE(errorOf("[sequence]\nframes = 3\npath = \"keyframes\"\n").find("sequence.keyframe"),
            std::string::npos);
  const std::string order = errorOf(
      "[sequence]\nframes = 9\npath = \"keyframes\"\n[[sequence.keyframe]]\nframe = 4\n"
      "[[sequence.keyframe]]\nframe = 4\nposition = [1, 2, 3]\n");
  EXPECT_NE(order.find("seq.toml:7:9: sequence.keyframe[1].frame: must be greater"),
            std::string::npos)
      << order;
  // A keyframe whose camera sits on its look-at: named with its frame.
  const std::string degenerate = errorOf(
      "[sequence]\nframes = 4\npath = \"keyframes\"\n[[sequence.keyframe]]\nframe = 2\n"
      "position = [0, 1, 0]\nlook_at = [0, 1, 0]\n");
  EXPECT_NE(degenerate.find("the camera of frame 0: look_at must differ"), std::string::npos)
      << degenerate;
  // Two keys either side of their look-at: the spline passes through it at frame 1.
  const std::string through = errorOf(
      "[sequence]\nframes = 3\npath = \"keyframes\"\n[[sequence.keyframe]]\nframe = 0\n"
      "position = [-1, 1, 0]\nlook_at = [0, 1, 0]\n[[sequence.keyframe]]\nframe = 2\n"
      "position = [1, 1, 0]\nlook_at = [0, 1, 0]\n");
  EXPECT_NE(through.find("sequence.keyframe: the camera of frame 1: look_at must differ"),
            std::string::npos)
      << through;
}

}  // namespace
}  // namespace cl
