#pragma once
// An axis-aligned box in world space (empty until extended).
#include <glm/vec3.hpp>

#include <limits>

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

// The intersection of two boxes (empty if they do not meet).
[[nodiscard]] Bounds intersect(const Bounds& a, const Bounds& b);

}  // namespace cl
