#include "node/scene/camera_path.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace cl {

namespace {

// Rodrigues: `v` turned by `radians` about the unit axis `k`.
glm::vec3 rotate(const glm::vec3& v, const glm::vec3& k, float radians) {
  const float c = std::cos(radians), s = std::sin(radians);
  return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0f - c);
}

// Uniform Catmull–Rom through p1 (u = 0) and p2 (u = 1).
glm::vec3 catmullRom(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2,
                     const glm::vec3& p3, float u) {
  const float u2 = u * u, u3 = u2 * u;
  return 0.5f * ((2.0f * p1) + (p2 - p0) * u + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * u2 +
                 (3.0f * p1 - p0 - 3.0f * p2 + p3) * u3);
}

}  // namespace

CameraSettings cameraAt(const CameraSettings& camera, const SequenceSettings& sequence, int frame) {
  CameraSettings c = camera;
  if (sequence.path == CameraPath::kOrbit) {
    if (sequence.frames <= 1) return c;
    const float angle = glm::radians(sequence.orbitDegrees) * static_cast<float>(frame) /
                        static_cast<float>(sequence.frames);
    c.position =
        camera.lookAt + rotate(camera.position - camera.lookAt, glm::normalize(camera.up), angle);
    return c;
  }
  const auto& keys = sequence.keyframes;
  if (keys.empty()) return c;
  auto at = [&](const Keyframe& k) {
    c.position = k.position, c.lookAt = k.lookAt, c.fovYDegrees = k.fovYDegrees;
    return c;
  };
  if (frame <= keys.front().frame) return at(keys.front());
  if (frame >= keys.back().frame) return at(keys.back());
  std::size_t i = 0;
  while (keys[i + 1].frame < frame) ++i;
  const Keyframe& k1 = keys[i];
  const Keyframe& k2 = keys[i + 1];
  const Keyframe& k0 = keys[i == 0 ? 0 : i - 1];
  const Keyframe& k3 = keys[std::min(i + 2, keys.size() - 1)];
  const float u = static_cast<float>(frame - k1.frame) / static_cast<float>(k2.frame - k1.frame);
  c.position = catmullRom(k0.position, k1.position, k2.position, k3.position, u);
  c.lookAt = catmullRom(k0.lookAt, k1.lookAt, k2.lookAt, k3.lookAt, u);
  c.fovYDegrees = k1.fovYDegrees + (k2.fovYDegrees - k1.fovYDegrees) * u;
  return c;
}

}  // namespace cl
