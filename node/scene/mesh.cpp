#include "node/scene/mesh.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace cl {

Bounds Mesh::bounds() const {
  Bounds b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

}  // namespace cl
