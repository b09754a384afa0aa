#include "node/scene/procedural.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cl {

namespace {

using glm::vec3;
constexpr float kPi = std::numbers::pi_v<float>;

// Appends geometry with explicit normals (rendering is double-sided; winding does not matter).
class Builder {
 public:
  std::uint32_t vertex(const vec3& p, const vec3& n) {
    mesh_.positions.push_back(p);
    mesh_.normals.push_back(glm::normalize(n));
    return static_cast<std::uint32_t>(mesh_.positions.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
  }
  // A flat planar quad a-b-c-d (in order around its boundary) with normal n.
  void quad(const vec3& a, const vec3& b, const vec3& c, const vec3& d, const vec3& n) {
    const auto i = vertex(a, n), j = vertex(b, n), k = vertex(c, n), l = vertex(d, n);
    triangle(i, j, k);
    triangle(i, k, l);
  }
  // An axis-aligned box [lo, hi] with outward normals.
  void box(const vec3& lo, const vec3& hi) {
    const vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    quad({hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z}, x);
    quad({lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z}, -x);
    quad({lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z}, y);
    quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z}, -y);
    quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, z);
    quad({lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, lo.z}, -z);
  }
  Mesh take() { return std::move(mesh_); }

 private:
  Mesh mesh_;
};

}  // namespace

Mesh makeBox(const BoxShape& s) {
  Builder b;
  b.box(-0.5f * s.size, 0.5f * s.size);
  return b.take();
}

Mesh makePlane(const PlaneShape& s) {
  Builder b;
  const float x = 0.5f * s.width, z = 0.5f * s.depth;
  b.quad({-x, 0, -z}, {-x, 0, z}, {x, 0, z}, {x, 0, -z}, {0, 1, 0});
  return b.take();
}

Mesh makeSphere(const SphereShape& s) {
  Builder b;
  const int rings = std::max(2, s.segments / 2), sectors = s.segments;
  for (int i = 0; i <= rings; ++i) {
    const float theta = kPi * static_cast<float>(i) / rings;
    for (int j = 0; j <= sectors; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / sectors;
      const vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                   std::sin(theta) * std::sin(phi));
      b.vertex(s.radius * n, n);
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (sectors + 1) + j);
      const auto c = static_cast<std::uint32_t>((i + 1) * (sectors + 1) + j);
      if (i > 0) b.triangle(a, c, a + 1);
      if (i + 1 < rings) b.triangle(a + 1, c, c + 1);
    }
  return b.take();
}

Mesh makeCylinder(const CylinderShape& s) {
  Builder b;
  const int n = s.segments;
  for (int j = 0; j <= n; ++j) {
    const float phi = 2.0f * kPi * static_cast<float>(j) / n;
    const vec3 radial(std::cos(phi), 0, std::sin(phi));
    b.vertex(s.radius * radial, radial);
    b.vertex(s.radius * radial + vec3(0, s.height, 0), radial);
  }
  for (int j = 0; j < n; ++j) {
    const auto a = static_cast<std::uint32_t>(2 * j);
    b.triangle(a, a + 1, a + 3);
    b.triangle(a, a + 3, a + 2);
  }
  for (int cap = 0; cap < 2; ++cap) {
    const float y = cap == 0 ? 0.0f : s.height;
    const vec3 normal(0, cap == 0 ? -1.0f : 1.0f, 0);
    const auto centre = b.vertex({0, y, 0}, normal);
    const auto first = centre + 1;
    for (int j = 0; j <= n; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / n;
      b.vertex({s.radius * std::cos(phi), y, s.radius * std::sin(phi)}, normal);
    }
    for (int j = 0; j < n; ++j)
      b.triangle(centre, first + static_cast<std::uint32_t>(j),
                 first + static_cast<std::uint32_t>(j + 1));
  }
  return b.take();
}

Mesh makeArch(const ArchShape& s) {
  Builder b;
  const float hw = 0.5f * s.width, r = 0.5f * s.span, ht = 0.5f * s.thickness;
  const float spring = s.spring, top = s.height;
  const vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);

  // Piers below the spring line: the solid between the outer side and the opening.
  if (spring > 0.0f) {
    for (float side : {-1.0f, 1.0f}) {
      const float outer = side * hw, inner = side * r;
      const float x0 = std::min(outer, inner), x1 = std::max(outer, inner);
      b.quad({x0, 0, ht}, {x1, 0, ht}, {x1, spring, ht}, {x0, spring, ht}, z);
      b.quad({x0, 0, -ht}, {x0, spring, -ht}, {x1, spring, -ht}, {x1, 0, -ht}, -z);
      b.quad({x0, 0, -ht}, {x1, 0, -ht}, {x1, 0, ht}, {x0, 0, ht}, -y);
      // The face towards the opening (jamb) and the outer face.
      b.quad({inner, 0, -ht}, {inner, 0, ht}, {inner, spring, ht}, {inner, spring, -ht}, -side * x);
      b.quad({outer, 0, -ht}, {outer, spring, -ht}, {outer, spring, ht}, {outer, 0, ht}, side * x);
    }
  }
  // Above the spring line: rays from the arch centre split the front into quads between the
  // semicircle and the outer rectangle; the rectangle's corners are among the ray angles.
  const float corner = std::atan2(top - spring, hw);
  std::vector<float> angles;
  for (int i = 0; i <= s.segments; ++i) angles.push_back(kPi * static_cast<float>(i) / s.segments);
  angles.push_back(corner);
  angles.push_back(kPi - corner);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](float a, float c) { return std::abs(a - c) < 1e-6f; }),
               angles.end());
  auto inner = [&](float t) { return glm::vec2(r * std::cos(t), spring + r * std::sin(t)); };
  auto outer = [&](float t) {
    const float c = std::cos(t), sn = std::sin(t);
    if (t <= corner + 1e-6f) return glm::vec2(hw, spring + hw * sn / c);
    if (t >= kPi - corner - 1e-6f) return glm::vec2(-hw, spring - hw * sn / c);
    return glm::vec2((top - spring) * c / sn, top);
  };
  for (std::size_t i = 0; i + 1 < angles.size(); ++i) {
    const glm::vec2 p0 = inner(angles[i]), p1 = inner(angles[i + 1]);
    const glm::vec2 q0 = outer(angles[i]), q1 = outer(angles[i + 1]);
    b.quad({p0, ht}, {q0, ht}, {q1, ht}, {p1, ht}, z);
    b.quad({p0, -ht}, {p1, -ht}, {q1, -ht}, {q0, -ht}, -z);
    // The intrados, smooth: normals point at the arch centre.
    const vec3 n0(-std::cos(angles[i]), -std::sin(angles[i]), 0);
    const vec3 n1(-std::cos(angles[i + 1]), -std::sin(angles[i + 1]), 0);
    const auto a = b.vertex({p0, -ht}, n0), c = b.vertex({p0, ht}, n0);
    const auto d = b.vertex({p1, ht}, n1), e = b.vertex({p1, -ht}, n1);
    b.triangle(a, c, d);
    b.triangle(a, d, e);
  }
  // Outer faces above the spring line.
  b.quad({hw, spring, -ht}, {hw, top, -ht}, {hw, top, ht}, {hw, spring, ht}, x);
  b.quad({-hw, spring, -ht}, {-hw, spring, ht}, {-hw, top, ht}, {-hw, top, -ht}, -x);
  b.quad({-hw, top, -ht}, {-hw, top, ht}, {hw, top, ht}, {hw, top, -ht}, y);
  return b.take();
}

Mesh makeStairs(const StairsShape& s) {
  Builder b;
  const float hw = 0.5f * s.width;
  const vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const float depth = s.run * s.steps, height = s.rise * s.steps;
  for (int k = 0; k < s.steps; ++k) {
    const float z0 = s.run * k, z1 = s.run * (k + 1);
    const float y0 = s.rise * k, y1 = s.rise * (k + 1);
    b.quad({-hw, y1, z0}, {-hw, y1, z1}, {hw, y1, z1}, {hw, y1, z0}, y);   // tread
    b.quad({-hw, y0, z0}, {-hw, y1, z0}, {hw, y1, z0}, {hw, y0, z0}, -z);  // riser
    b.quad({hw, 0, z0}, {hw, y1, z0}, {hw, y1, z1}, {hw, 0, z1}, x);       // side strips
    b.quad({-hw, 0, z0}, {-hw, 0, z1}, {-hw, y1, z1}, {-hw, y1, z0}, -x);
  }
  b.quad({-hw, 0, depth}, {hw, 0, depth}, {hw, height, depth}, {-hw, height, depth}, z);
  b.quad({-hw, 0, 0}, {hw, 0, 0}, {hw, 0, depth}, {-hw, 0, depth}, -y);
  return b.take();
}

void transformMesh(Mesh& mesh, const Transform& t) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), t.translate);
  m = glm::rotate(m, glm::radians(t.rotateDegrees.z), vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(t.rotateDegrees.y), vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(t.rotateDegrees.x), vec3(1, 0, 0));
  m = glm::scale(m, t.scale);
  const glm::mat3 normalMatrix = glm::inverseTranspose(glm::mat3(m));
  for (auto& p : mesh.positions) p = vec3(m * glm::vec4(p, 1.0f));
  for (auto& n : mesh.normals) n = glm::normalize(normalMatrix * n);
}

}  // namespace cl
