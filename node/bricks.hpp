#pragma once
// Brick mode's split of the scene: a kd-tree over the triangles' centroids (mpi/kd_tree), and each
// brick's share of the triangles, assigned by centroid.
#include "mpi/kd_tree.hpp"
#include "node/scene/scene.hpp"

namespace cl {

[[nodiscard]] mpi::KdTree brickTree(const Scene& scene, int bricks);

// The triangles of `scene` whose centroid lies in `brick` (bounds stay the whole scene's).
[[nodiscard]] Scene brickScene(const Scene& scene, const mpi::KdTree& tree, int brick);

}  // namespace cl
