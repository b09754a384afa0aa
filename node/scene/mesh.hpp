#pragma once
// Triangle meshes in world space, as the passes draw them.
#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace cl {

struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};

  void extend(const glm::vec3& p);
  void extend(const Bounds& b);
  [[nodiscard]] bool empty() const { return lo.x > hi.x; }
  [[nodiscard]] glm::vec3 center() const { return 0.5f * (lo + hi); }
  [[nodiscard]] float radius() const;  // of the bounding sphere about center()
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // one per position, unit length
  std::vector<std::uint32_t> indices;
  glm::vec3 albedo{0.7f};

  [[nodiscard]] std::size_t triangleCount() const { return indices.size() / 3; }
  [[nodiscard]] Bounds bounds() const;
};

}  // namespace cl
