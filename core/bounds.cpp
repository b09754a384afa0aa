#include "core/bounds.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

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

Bounds intersect(const Bounds& a, const Bounds& b) {
  Bounds out;
  const glm::vec3 lo = glm::max(a.lo, b.lo), hi = glm::min(a.hi, b.hi);
  if (glm::all(glm::lessThan(lo, hi))) out.lo = lo, out.hi = hi;
  return out;
}

}  // namespace cl
