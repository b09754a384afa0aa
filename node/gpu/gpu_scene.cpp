#include "node/gpu/gpu_scene.hpp"

#include <limits>
#include <vector>

#include "core/check.hpp"
#include "node/gl/check.hpp"

namespace cl {

namespace {
struct Vertex {
  float position[3];
  float normal[3];
  float albedo[3];
};
}  // namespace

GpuScene::GpuScene(const Scene& scene)
    : vao_(gl::VertexArray::create()),
      vertices_(gl::Buffer::create()),
      indices_(gl::Buffer::create()) {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  for (const Mesh& m : scene.meshes) {
    const auto base = vertices.size();
    CL_CHECK_LE(base + m.positions.size(), std::numeric_limits<std::uint32_t>::max());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const auto& p = m.positions[i];
      const auto& n = m.normals[i];
      vertices.push_back({{p.x, p.y, p.z}, {n.x, n.y, n.z}, {m.albedo.r, m.albedo.g, m.albedo.b}});
    }
    for (std::uint32_t index : m.indices)
      indices.push_back(static_cast<std::uint32_t>(base) + index);
  }
  indexCount_ = indices.size();
  glNamedBufferStorage(
      vertices_.id(),
      static_cast<GLsizeiptr>(std::max<std::size_t>(1, vertices.size()) * sizeof(Vertex)),
      vertices.empty() ? nullptr : vertices.data(), 0);
  glNamedBufferStorage(
      indices_.id(),
      static_cast<GLsizeiptr>(std::max<std::size_t>(1, indices.size()) * sizeof(std::uint32_t)),
      indices.empty() ? nullptr : indices.data(), 0);
  glVertexArrayVertexBuffer(vao_.id(), 0, vertices_.id(), 0, sizeof(Vertex));
  glVertexArrayElementBuffer(vao_.id(), indices_.id());
  const GLuint offsets[] = {offsetof(Vertex, position), offsetof(Vertex, normal),
                            offsetof(Vertex, albedo)};
  for (GLuint attribute = 0; attribute < 3; ++attribute) {
    glEnableVertexArrayAttrib(vao_.id(), attribute);
    glVertexArrayAttribFormat(vao_.id(), attribute, 3, GL_FLOAT, GL_FALSE, offsets[attribute]);
    glVertexArrayAttribBinding(vao_.id(), attribute, 0);
  }
  gl::checkGl("uploading the scene");
}

void GpuScene::draw() const {
  if (indexCount_ == 0) return;
  glBindVertexArray(vao_.id());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indexCount_), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace cl
