// Writes the OpenVDB files the CLI tests read into the folder given: a good cloud (float grid
// "density") and bad ones — a grid of the wrong type, a non-finite density, a negative density.
//   make_test_volumes OUT_FOLDER
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "node/scene/volume.hpp"

namespace {

template <class Grid>
void write(const std::string& path, typename Grid::Ptr grid) {
  grid->setName("density");
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.1));
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

openvdb::FloatGrid::Ptr floatGrid(float inside, float odd) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto a = grid->getAccessor();
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) a.setValue(openvdb::Coord(i, j, k), inside);
  a.setValue(openvdb::Coord(3, 4, 5), odd);
  return grid;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_volumes OUT_FOLDER\n");
    return 2;
  }
  openvdb::initialize();
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  cl::Bounds box;
  box.extend(glm::vec3(-1.0f, 0.0f, -1.0f));
  box.extend(glm::vec3(1.0f, 1.5f, 1.0f));
  cl::writeProceduralVdb(cl::ProceduralVolume::kCloud, box, 0.05f, 2.0f, out + "/cloud.vdb",
                         "density");
  auto vec = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
  vec->getAccessor().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1.0f));
  write<openvdb::Vec3SGrid>(out + "/vector.vdb", vec);
  write<openvdb::FloatGrid>(out + "/nan.vdb",
                            floatGrid(1.0f, std::numeric_limits<float>::quiet_NaN()));
  write<openvdb::FloatGrid>(out + "/negative.vdb", floatGrid(1.0f, -0.5f));
  std::printf("wrote cloud.vdb, vector.vdb, nan.vdb, negative.vdb in %s\n", out.c_str());
  return 0;
}
