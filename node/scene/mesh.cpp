#include "node/scene/mesh.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace cl {

void Bounds::extend(const glm::vec3& p) {
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

void Bounds::extend(const Bounds& b) {
  if (b.empty()) return;
  extend(b.lo);
  extend(b.hi);
}

float Bounds::radius() const {
  return empty() ? 0.0f : 0.5f * glm::length(hi - lo);
}

Bounds Mesh::bounds() const {
  Bounds b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

}  // namespace cl
