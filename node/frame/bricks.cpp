#include "node/frame/bricks.hpp"

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <unordered_map>

namespace cl {

namespace {

decomp::Point3 centroid(const Mesh& m, std::size_t t) {
  const glm::vec3 c = (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] +
                       m.positions[m.indices[3 * t + 2]]) /
                      3.0f;
  return {c.x, c.y, c.z};
}

}  // namespace

decomp::KdTree brickTree(const Scene& scene, int bricks, const Bounds* volume,
                         BrickBalance balance) {
  const bool withVolume = volume && !volume->empty();
  std::vector<decomp::Point3> points;
  if (!withVolume || balance == BrickBalance::kMixed)
    for (const Mesh& m : scene.meshes)
      for (std::size_t t = 0; t < m.triangleCount(); ++t) points.push_back(centroid(m, t));
  std::vector<double> weights(points.size(), 1.0);
  if (withVolume) {
    constexpr int kLattice = 32;
    const double each = std::max<double>(1.0, static_cast<double>(points.size())) /
                        (kLattice * kLattice * kLattice);
    for (int k = 0; k < kLattice; ++k)
      for (int j = 0; j < kLattice; ++j)
        for (int i = 0; i < kLattice; ++i) {
          const glm::vec3 f = (glm::vec3(i, j, k) + 0.5f) / static_cast<float>(kLattice);
          const glm::vec3 p = volume->lo + f * (volume->hi - volume->lo);
          points.push_back({p.x, p.y, p.z});
          weights.push_back(each);
        }
  }
  const Bounds& b = scene.bounds;
  const decomp::Box box =
      b.empty() ? decomp::Box{} : decomp::Box{{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}};
  return decomp::KdTree::build(box, points, weights, bricks);
}

Bounds brickBounds(const decomp::KdTree& tree, int brick) {
  const decomp::Box& b = tree.brick(brick);
  Bounds out;
  out.extend(glm::vec3(b.lo[0], b.lo[1], b.lo[2]));
  out.extend(glm::vec3(b.hi[0], b.hi[1], b.hi[2]));
  return out;
}

Scene brickScene(const Scene& scene, const decomp::KdTree& tree, int brick) {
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
