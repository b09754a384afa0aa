#pragma once
// Triangle meshes in world space, as the passes draw them.
#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

#include "core/bounds.hpp"

namespace cl {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // one per position, unit length
  std::vector<std::uint32_t> indices;
  glm::vec3 albedo{0.7f};

  [[nodiscard]] std::size_t triangleCount() const { return indices.size() / 3; }
  [[nodiscard]] Bounds bounds() const;
};

}  // namespace cl
