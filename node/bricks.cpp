#include "node/bricks.hpp"

#include <unordered_map>

namespace cl {

namespace {

mpi::Point3 centroid(const Mesh& m, std::size_t t) {
  const glm::vec3 c = (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] +
                       m.positions[m.indices[3 * t + 2]]) /
                      3.0f;
  return {c.x, c.y, c.z};
}

}  // namespace

mpi::KdTree brickTree(const Scene& scene, int bricks) {
  std::vector<mpi::Point3> points;
  for (const Mesh& m : scene.meshes)
    for (std::size_t t = 0; t < m.triangleCount(); ++t) points.push_back(centroid(m, t));
  const Bounds& b = scene.bounds;
  const mpi::Box box =
      b.empty() ? mpi::Box{} : mpi::Box{{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}};
  return mpi::KdTree::build(box, points, {}, bricks);
}

Scene brickScene(const Scene& scene, const mpi::KdTree& tree, int brick) {
  Scene out;
  out.bounds = scene.bounds;
  for (const Mesh& m : scene.meshes) {
    Mesh part;
    part.albedo = m.albedo;
    std::unordered_map<std::uint32_t, std::uint32_t> remap;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      if (tree.brickOf(centroid(m, t)) != brick) continue;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = m.indices[3 * t + k];
        auto [it, inserted] = remap.emplace(v, static_cast<std::uint32_t>(part.positions.size()));
        if (inserted) {
          part.positions.push_back(m.positions[v]);
          part.normals.push_back(m.normals[v]);
        }
        part.indices.push_back(it->second);
      }
    }
    if (!part.indices.empty()) out.meshes.push_back(std::move(part));
  }
  return out;
}

}  // namespace cl
