#pragma once
// Brick mode's split of the scene: a kd-tree over the triangles' centroids (mpi/kd_tree), and each
// brick's share of the triangles, assigned by centroid; bricks are also the volume's split.
#include "decomp/kd_tree.hpp"
#include "node/scene/scene.hpp"

namespace cl {

// Balanced by the triangles, and with a volume by its box — the box, not the voxels, so that no
// rank reads the grid to plan the split: a lattice of 32³ equal weights over it. kVolume: the
// lattice alone (the bricks split the volume's box evenly, to a lattice step: each rank's block is
// 1/N of the volume plus its ghost layer); kMixed: the lattice's weights add up to the triangle
// count (half the balance each).
[[nodiscard]] decomp::KdTree brickTree(const Scene& scene, int bricks,
                                       const Bounds* volume = nullptr,
                                       BrickBalance balance = BrickBalance::kVolume);

// Brick `brick`'s box.
[[nodiscard]] Bounds brickBounds(const decomp::KdTree& tree, int brick);

// The triangles of `scene` whose centroid lies in `brick` (bounds stay the whole scene's).
[[nodiscard]] Scene brickScene(const Scene& scene, const decomp::KdTree& tree, int brick);

}  // namespace cl
