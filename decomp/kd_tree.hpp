#pragma once
// Sort-last decomposition: a kd-tree that splits the scene's bounds into N bricks (any N), balanced
// by weighted points (triangle centroids; voxel counts once volumes exist), and the front-to-back
// order of the bricks for a view point or a direction of travel.
#include <array>
#include <span>
#include <vector>

namespace cl::decomp {

using Point3 = std::array<float, 3>;

struct Box {
  Point3 lo{0, 0, 0};
  Point3 hi{0, 0, 0};
};

class KdTree {
 public:
  // Each split halves the brick count (⌊n/2⌋ left, ⌈n/2⌉ right) across the longest axis of the
  // node's box, at the plane that gives the left side its share of the weight.
  [[nodiscard]] static KdTree build(const Box& bounds, std::span<const Point3> points,
                                    std::span<const double> weights, int bricks);

  [[nodiscard]] int brickCount() const { return static_cast<int>(bricks_.size()); }
  [[nodiscard]] const Box& brick(int i) const { return bricks_[i]; }
  // The brick whose half-open box holds p (points outside the bounds go to the nearest side).
  [[nodiscard]] int brickOf(const Point3& p) const;
  // Bricks nearest first as seen from `eye`.
  [[nodiscard]] std::vector<int> frontToBack(const Point3& eye) const;
  // Bricks in the order a ray travelling along `direction` meets them (a light's order).
  [[nodiscard]] std::vector<int> frontToBackAlong(const Point3& direction) const;

  // The tree itself (node 0 the root), for walks elsewhere (the GPU's brick look-up).
  struct Node {
    int axis = -1;  // -1: a leaf
    float split = 0.0f;
    int left = -1, right = -1;
    int brick = -1;
  };
  [[nodiscard]] const std::vector<Node>& nodes() const { return nodes_; }

 private:
  int grow(const Box& box, std::vector<int>& items, std::size_t first, std::size_t last, int n,
           std::span<const Point3> points, std::span<const double> weights);
  template <class FirstIsLeft>
  void order(int node, FirstIsLeft&& firstIsLeft, std::vector<int>& out) const;

  std::vector<Node> nodes_;
  std::vector<Box> bricks_;
};

}  // namespace cl::decomp
