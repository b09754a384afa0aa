#pragma once
// The scene a rank renders: every configured object as a world-space mesh.
#include <vector>

#include "node/scene/mesh.hpp"
#include "node/settings/settings.hpp"

namespace cl {

struct Scene {
  std::vector<Mesh> meshes;
  Bounds bounds;

  [[nodiscard]] std::size_t triangleCount() const;
};

// Builds every object of the config (procedural or imported). Throws InputError.
[[nodiscard]] Scene buildScene(const Config& config);

}  // namespace cl
