// Mesh files through Assimp: a good OBJ, and the bad ones each with a message naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "node/scene/mesh_import.hpp"

namespace cl {
namespace {

class MeshImport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("clusterlight-mesh-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string errorOf(const std::string& path) {
    try {
      (void)importMesh(path, "scene.toml:7:1: object[2].file");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(MeshImport, ObjQuadBecomesTwoTriangles) {
  const auto path = write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const Mesh m = importMesh(path, "here");
  EXPECT_EQ(m.triangleCount(), 2u);
  const Bounds b = m.bounds();
  EXPECT_EQ(b.lo, glm::vec3(0, 0, 0));
  EXPECT_EQ(b.hi, glm::vec3(1, 1, 0));
  for (const auto& n : m.normals) EXPECT_NEAR(std::abs(n.z), 1.0f, 1e-5f);
}

TEST_F(MeshImport, PlyTriangle) {
  const auto path = write("t.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                          "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                          "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 0 1\n3 0 1 2\n");
  EXPECT_EQ(importMesh(path, "here").triangleCount(), 1u);
}

TEST_F(MeshImport, GltfTriangleWithNodeTransform) {
  // glTF 2.0, one triangle (0,0,0) (1,0,0) (0,1,0) in an embedded buffer, under a node that moves
  // it by +2 in z: the import applies node transforms.
  const auto path = write("t.gltf", R"({
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0, "translation": [0, 0, 2]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"byteLength": 36,
                 "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}]
  })");
  const Mesh m = importMesh(path, "here");
  EXPECT_EQ(m.triangleCount(), 1u);
  const Bounds b = m.bounds();
  EXPECT_EQ(b.lo, glm::vec3(0, 0, 2));
  EXPECT_EQ(b.hi, glm::vec3(1, 1, 2));
}

TEST_F(MeshImport, MissingFile) {
  const std::string e = errorOf((dir_ / "nope.obj").string());
  EXPECT_NE(e.find("scene.toml:7:1: object[2].file"), std::string::npos) << e;
  EXPECT_NE(e.find("nope.obj: mesh file not found"), std::string::npos) << e;
}

TEST_F(MeshImport, EmptyAndDegenerateFiles) {
  EXPECT_NE(errorOf(write("empty.obj", "")).find("empty.obj"), std::string::npos);
  const std::string e = errorOf(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"));
  EXPECT_NE(e.find("no (non-degenerate) triangles"), std::string::npos) << e;
}

TEST_F(MeshImport, NonFiniteVertex) {
  const std::string e = errorOf(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_NE(e.find("nan.obj"), std::string::npos) << e;
}

}  // namespace
}  // namespace cl
