#include "node/scene/scene.hpp"

#include <type_traits>

#include "node/scene/mesh_import.hpp"
#include "node/scene/procedural.hpp"

namespace cl {

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& m : meshes) n += m.triangleCount();
  return n;
}

Scene buildScene(const Config& config) {
  Scene scene;
  for (const ObjectSettings& object : config.objects) {
    Mesh mesh = std::visit(
        [&](const auto& shape) -> Mesh {
          using S = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<S, BoxShape>)
            return makeBox(shape);
          else if constexpr (std::is_same_v<S, PlaneShape>)
            return makePlane(shape);
          else if constexpr (std::is_same_v<S, SphereShape>)
            return makeSphere(shape);
          else if constexpr (std::is_same_v<S, CylinderShape>)
            return makeCylinder(shape);
          else if constexpr (std::is_same_v<S, ArchShape>)
            return makeArch(shape);
          else if constexpr (std::is_same_v<S, StairsShape>)
            return makeStairs(shape);
          else
            return importMesh(shape.path, object.where + ".file");
        },
        object.shape);
    transformMesh(mesh, object.transform);
    mesh.albedo = object.albedo;
    scene.bounds.extend(mesh.bounds());
    scene.meshes.push_back(std::move(mesh));
  }
  return scene;
}

}  // namespace cl
