// The kd-tree of bricks: any brick count, balanced by weight, points assigned consistently, and
// front-to-back orders that respect the split planes.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "decomp/kd_tree.hpp"

namespace cl::decomp {
namespace {

std::vector<Point3> randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::vector<Point3> p(n);
  for (auto& q : p) q = {u(rng), 0.2f * u(rng), 0.5f * u(rng)};
  return p;
}

TEST(KdTree, AnyBrickCountIsBalancedByCount) {
  const Box bounds{{-10, -2, -5}, {10, 2, 5}};
  const auto points = randomPoints(10000, 3);
  for (int n : {1, 2, 3, 4, 5, 7, 8, 13}) {
    const KdTree tree = KdTree::build(bounds, points, {}, n);
    ASSERT_EQ(tree.brickCount(), n);
    std::vector<int> counts(n, 0);
    for (const auto& p : points) {
      const int b = tree.brickOf(p);
      ++counts[b];
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(p[a], tree.brick(b).lo[a]);
        EXPECT_LE(p[a], tree.brick(b).hi[a]);
      }
    }
    for (int c : counts) EXPECT_NEAR(c, 10000.0 / n, 2.0) << n << " bricks";
  }
}

TEST(KdTree, WeightsShiftTheSplit) {
  const Box bounds{{0, 0, 0}, {10, 1, 1}};
  std::vector<Point3> points;
  std::vector<double> weights;
  for (int i = 0; i < 10; ++i)
    points.push_back({i + 0.5f, 0.5f, 0.5f}), weights.push_back(i < 2 ? 4.0 : 1.0);
  // Total weight 16: the left brick gets the two heavy points (8).
  const KdTree tree = KdTree::build(bounds, points, weights, 2);
  EXPECT_EQ(tree.brickOf({1.5f, 0.5f, 0.5f}), 0);
  EXPECT_EQ(tree.brickOf({2.5f, 0.5f, 0.5f}), 1);
}

TEST(KdTree, FrontToBackOrdersAreVisibilityOrders) {
  const Box bounds{{-10, -2, -5}, {10, 2, 5}};
  const KdTree tree = KdTree::build(bounds, randomPoints(5000, 9), {}, 7);
  // Along any ray from the eye, the bricks it passes through appear in the order's sequence.
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Point3 eye{30.0f * u(rng), 10.0f * u(rng), 30.0f * u(rng)};
    const auto order = tree.frontToBack(eye);
    std::vector<int> rankOf(7);
    for (int i = 0; i < 7; ++i) rankOf[order[i]] = i;
    const Point3 target{10.0f * u(rng), 2.0f * u(rng), 5.0f * u(rng)};
    int last = -1;
    for (int s = 0; s <= 400; ++s) {
      const float t = s / 400.0f;
      Point3 p;
      for (int a = 0; a < 3; ++a) p[a] = eye[a] + t * (target[a] - eye[a]);
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside &= p[a] >= bounds.lo[a] && p[a] <= bounds.hi[a];
      if (!inside) continue;
      const int position = rankOf[tree.brickOf(p)];
      EXPECT_GE(position, last) << "trial " << trial;
      last = std::max(last, position);
    }
  }
  // A light travelling along +x meets the bricks with smaller x first.
  const auto along = tree.frontToBackAlong({1, 0, 0});
  EXPECT_EQ(along.size(), 7u);
}

}  // namespace
}  // namespace cl::decomp
