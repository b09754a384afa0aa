// Procedural primitives: valid indices, unit normals, and the extents their parameters promise.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "node/scene/procedural.hpp"

namespace cl {
namespace {

void expectWellFormed(const Mesh& m) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_GT(m.indices.size(), 0u);
  for (auto i : m.indices) ASSERT_LT(i, m.positions.size());
  for (const auto& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

void expectBounds(const Mesh& m, glm::vec3 lo, glm::vec3 hi) {
  const Bounds b = m.bounds();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.lo[i], lo[i], 1e-5f) << "axis " << i;
    EXPECT_NEAR(b.hi[i], hi[i], 1e-5f) << "axis " << i;
  }
}

TEST(Procedural, BoxPlaneSphereCylinder) {
  const Mesh box = makeBox({{2, 4, 6}});
  expectWellFormed(box);
  expectBounds(box, {-1, -2, -3}, {1, 2, 3});
  EXPECT_EQ(box.triangleCount(), 12u);
  const Mesh plane = makePlane({4, 2});
  expectWellFormed(plane);
  expectBounds(plane, {-2, 0, -1}, {2, 0, 1});
  const Mesh sphere = makeSphere({1.5f, 16});
  expectWellFormed(sphere);
  for (const auto& p : sphere.positions) EXPECT_NEAR(glm::length(p), 1.5f, 1e-5f);
  const Mesh cylinder = makeCylinder({0.5f, 3.0f, 12});
  expectWellFormed(cylinder);
  expectBounds(cylinder, {-0.5f, 0, -0.5f}, {0.5f, 3, 0.5f});
}

TEST(Procedural, ArchLeavesItsOpeningFree) {
  const ArchShape s{3.0f, 4.0f, 0.5f, 2.0f, 1.8f, 24};
  const Mesh arch = makeArch(s);
  expectWellFormed(arch);
  expectBounds(arch, {-1.5f, 0, -0.25f}, {1.5f, 4.0f, 0.25f});
  // No triangle's centroid lies strictly inside the opening (the semicircle or the rectangle
  // below its spring line), away from the faces that bound it.
  for (std::size_t t = 0; t < arch.indices.size(); t += 3) {
    const glm::vec3 c = (arch.positions[arch.indices[t]] + arch.positions[arch.indices[t + 1]] +
                         arch.positions[arch.indices[t + 2]]) /
                        3.0f;
    const bool belowSpring = c.y < s.spring - 1e-3f && std::abs(c.x) < 0.5f * s.span - 1e-3f;
    const bool inHead = glm::length(glm::vec2(c.x, c.y - s.spring)) < 0.5f * s.span * 0.9f;
    EXPECT_FALSE(belowSpring || inHead) << c.x << " " << c.y;
  }
}

TEST(Procedural, StairsRiseAndRun) {
  const Mesh stairs = makeStairs({4, 2.0f, 0.2f, 0.3f});
  expectWellFormed(stairs);
  expectBounds(stairs, {-1, 0, 0}, {1, 0.8f, 1.2f});
}

TEST(Procedural, TransformMovesPointsAndTurnsNormals) {
  Mesh m = makePlane({2, 2});
  Transform t;
  t.translate = {0, 1, -3};
  t.rotateDegrees = {90, 0, 0};  // +y normal turns to +z
  t.scale = glm::vec3(2.0f);
  transformMesh(m, t);
  for (const auto& n : m.normals) {
    EXPECT_NEAR(n.z, 1.0f, 1e-6f);
  }
  for (const auto& p : m.positions) EXPECT_NEAR(p.z, -3.0f, 1e-5f);
  expectBounds(m, {-2, -1, -3}, {2, 3, -3});
}

}  // namespace
}  // namespace cl
