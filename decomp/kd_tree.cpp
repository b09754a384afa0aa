#include "decomp/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/check.hpp"

namespace cl::decomp {

KdTree KdTree::build(const Box& bounds, std::span<const Point3> points,
                     std::span<const double> weights, int bricks) {
  CL_CHECK_GE(bricks, 1);
  CL_CHECK(weights.empty() || weights.size() == points.size());
  KdTree tree;
  std::vector<int> items(points.size());
  std::iota(items.begin(), items.end(), 0);
  tree.grow(bounds, items, 0, items.size(), bricks, points, weights);
  return tree;
}

int KdTree::grow(const Box& box, std::vector<int>& items, std::size_t first, std::size_t last,
                 int n, std::span<const Point3> points, std::span<const double> weights) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (n == 1) {
    nodes_[index].brick = static_cast<int>(bricks_.size());
    bricks_.push_back(box);
    return index;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (box.hi[a] - box.lo[a] > box.hi[axis] - box.lo[axis]) axis = a;
  const int nLeft = n / 2;
  auto weightOf = [&](int i) { return weights.empty() ? 1.0 : weights[i]; };
  std::sort(items.begin() + first, items.begin() + last,
            [&](int a, int b) { return points[a][axis] < points[b][axis]; });
  double total = 0.0;
  for (std::size_t i = first; i < last; ++i) total += weightOf(items[i]);
  // The split plane: between the items where the running weight reaches the left share.
  float split = 0.5f * (box.lo[axis] + box.hi[axis]);
  std::size_t cut = first;
  if (total > 0.0) {
    const double target = total * nLeft / n;
    double running = 0.0;
    while (cut < last && running + 0.5 * weightOf(items[cut]) < target)
      running += weightOf(items[cut++]);
    if (cut > first && cut < last)
      split = 0.5f * (points[items[cut - 1]][axis] + points[items[cut]][axis]);
    else if (cut == last && last > first)
      split = std::nextafter(points[items[last - 1]][axis], box.hi[axis]);
    else if (cut == first && last > first)
      split = points[items[first]][axis];
    split = std::clamp(split, box.lo[axis], box.hi[axis]);
  }
  // Items go by the plane itself, so brickOf agrees with the assignment.
  cut = static_cast<std::size_t>(
      std::partition_point(items.begin() + first, items.begin() + last,
                           [&](int i) { return points[i][axis] < split; }) -
      items.begin());
  Box leftBox = box, rightBox = box;
  leftBox.hi[axis] = split;
  rightBox.lo[axis] = split;
  nodes_[index].axis = axis;
  nodes_[index].split = split;
  const int left = grow(leftBox, items, first, cut, nLeft, points, weights);
  const int right = grow(rightBox, items, cut, last, n - nLeft, points, weights);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

int KdTree::brickOf(const Point3& p) const {
  int node = 0;
  while (nodes_[node].axis >= 0)
    node = p[nodes_[node].axis] < nodes_[node].split ? nodes_[node].left : nodes_[node].right;
  return nodes_[node].brick;
}

template <class FirstIsLeft>
void KdTree::order(int node, FirstIsLeft&& firstIsLeft, std::vector<int>& out) const {
  const Node& n = nodes_[node];
  if (n.axis < 0) {
    out.push_back(n.brick);
    return;
  }
  const bool leftFirst = firstIsLeft(n);
  order(leftFirst ? n.left : n.right, firstIsLeft, out);
  order(leftFirst ? n.right : n.left, firstIsLeft, out);
}

std::vector<int> KdTree::frontToBack(const Point3& eye) const {
  std::vector<int> out;
  order(
      0, [&](const Node& n) { return eye[n.axis] < n.split; }, out);
  return out;
}

std::vector<int> KdTree::frontToBackAlong(const Point3& direction) const {
  std::vector<int> out;
  order(
      0, [&](const Node& n) { return direction[n.axis] >= 0.0f; }, out);
  return out;
}

}  // namespace cl::decomp
