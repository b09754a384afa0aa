// Volumes: OpenVDB files read as dense blocks of a clip box, procedural grids
// through the same path, and the majorant grid's bound.
#include <gtest/gtest.h>

#include <glm/common.hpp>

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/errors.hpp"
#include "node/scene/control_grid.hpp"
#include "node/scene/majorant_grid.hpp"
#include "node/scene/volume.hpp"

namespace cl {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("clusterlight_" + name)).string();
}

Bounds unitBox() {
  Bounds b;
  b.extend(glm::vec3(0.0f));
  b.extend(glm::vec3(1.0f));
  return b;
}

Bounds box(glm::vec3 lo, glm::vec3 hi) {
  Bounds b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

TEST(Volume, HomogeneousBoxReadsBackAsItsDensity) {
  const std::string path = tempPath("box.vdb");
  writeProceduralVdb(ProceduralVolume::kHomogeneousBox, unitBox(), 0.05f, 2.0f, path, "density");
  const DenseVolume v = readVdbBlock(path, "density", box(glm::vec3(0.2f), glm::vec3(0.6f)), 1);
  // The clip box's voxels (0.2 … 0.6 at 0.05: indices 4 … 12) and one ghost voxel each side.
  EXPECT_EQ(v.size, glm::ivec3(11));
  EXPECT_EQ(v.first, glm::ivec3(3));
  for (float value : v.values) EXPECT_EQ(value, 2.0f);
  EXPECT_FLOAT_EQ(v.trilinear(glm::vec3(0.33f, 0.41f, 0.52f)), 2.0f);
  std::filesystem::remove(path);
}

TEST(Volume, LinearRampIsReproducedByTrilinearLookups) {
  // A density linear in x is sampled exactly at voxel centres, and trilinear interpolation of a
  // linear function is that function.
  const std::string path = tempPath("ramp.vdb");
  writeProceduralVdb(ProceduralVolume::kLinearRamp, unitBox(), 0.05f, 3.0f, path, "density");
  const DenseVolume v = readVdbBlock(path, "density", box(glm::vec3(0.1f), glm::vec3(0.9f)), 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.15f, 0.85f);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    EXPECT_NEAR(v.trilinear(p), 3.0f * p.x, 2e-5f);
  }
  std::filesystem::remove(path);
}

TEST(Volume, MajorantBoundsEveryTrilinearLookupOfItsCell) {
  // Majorant ≥ density everywhere, for every cell size.
  const std::string path = tempPath("cloud.vdb");
  writeProceduralVdb(ProceduralVolume::kCloud, unitBox(), 0.02f, 4.0f, path, "density");
  const DenseVolume v = readVdbBlock(path, "density", unitBox(), 1);
  float peak = 0.0f;
  for (float value : v.values) peak = std::max(peak, value);
  ASSERT_GT(peak, 0.5f);  // the cloud has substance
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int cell : {1, 2, 4, 8, 16}) {
    const MajorantGrid g = buildMajorantGrid(v, cell);
    float tightest = 1e30f;
    for (int i = 0; i < 100000; ++i) {
      const glm::vec3 p(u(rng), u(rng), u(rng));
      const glm::ivec3 c = g.cellOf(v.toStored(p));
      const float density = v.trilinear(p), bound = g.at(c.x, c.y, c.z);
      ASSERT_LE(density, bound) << "cell size " << cell << " at " << p.x << "," << p.y << ","
                                << p.z;
      tightest = std::min(tightest, bound - density);
      // The lower bound (decomposition tracking's control, the control grid's range) too.
      ASSERT_GE(density, g.min[(static_cast<std::size_t>(c.z) * g.cells.y + c.y) * g.cells.x + c.x])
          << "cell size " << cell;
    }
    EXPECT_GE(tightest, 0.0f);
    // The control grid: every look-up of a cell within its residual bound of its control.
    const ControlGrid control = buildControlGrid(v, cell, false, 1.0f, 0.05);
    for (int i = 0; i < 20000; ++i) {
      const glm::vec3 p(u(rng), u(rng), u(rng));
      const glm::ivec3 c = g.cellOf(v.toStored(p));
      const std::size_t at = (static_cast<std::size_t>(c.z) * g.cells.y + c.y) * g.cells.x + c.x;
      ASSERT_LE(std::abs(v.trilinear(p) - control.control[at]), control.residual[at] * 1.000001f)
          << "control cell size " << cell;
    }
  }
  // A homogeneous medium's majorant is its density.
  const std::string boxPath = tempPath("box2.vdb");
  writeProceduralVdb(ProceduralVolume::kHomogeneousBox, unitBox(), 0.05f, 2.0f, boxPath, "density");
  const DenseVolume b = readVdbBlock(boxPath, "density", box(glm::vec3(0.2f), glm::vec3(0.8f)), 1);
  const MajorantGrid g = buildMajorantGrid(b, 4);
  for (float m : g.max) EXPECT_EQ(m, 2.0f);
  for (float m : g.min) EXPECT_EQ(m, 2.0f);
  // Its control is the density, with no residual: no estimator looks anything up there.
  const ControlGrid c = buildControlGrid(b, 4, true, 2.0f, 0.05);
  for (std::size_t i = 0; i < c.control.size(); ++i) {
    EXPECT_EQ(c.control[i], 2.0f);
    EXPECT_EQ(c.residual[i], 0.0f);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(boxPath);
}

TEST(Volume, BadFilesAreBadInput) {
  auto message = [](const std::string& path, const std::string& grid) {
    try {
      (void)readVdbBlock(path, grid, unitBox(), 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      message("/no/such/file.vdb", "density").find("/no/such/file.vdb: volume file not found"),
      std::string::npos);
  const std::string path = tempPath("named.vdb");
  writeProceduralVdb(ProceduralVolume::kHomogeneousBox, unitBox(), 0.1f, 1.0f, path, "smoke");
  EXPECT_NE(message(path, "density").find("no grid named 'density'"), std::string::npos);
  // A grid of another type, and negative densities.
  openvdb::Int32Grid::Ptr ints = openvdb::Int32Grid::create(0);
  ints->setName("density");
  openvdb::io::File(path).write({ints});
  EXPECT_NE(message(path, "density").find("not float"), std::string::npos)
      << message(path, "density");
  openvdb::FloatGrid::Ptr negative = openvdb::FloatGrid::create(0.0f);
  negative->setName("density");
  negative->getAccessor().setValue(openvdb::Coord(2, 2, 2), -1.0f);
  openvdb::io::File(path).write({negative});
  EXPECT_NE(message(path, "density").find("must be finite and ≥ 0"), std::string::npos);
  const std::string garbage = tempPath("garbage.vdb");
  { std::ofstream(garbage) << "not a vdb file"; }
  EXPECT_NE(message(garbage, "density").find("cannot read the OpenVDB file"), std::string::npos)
      << message(garbage, "density");
  std::filesystem::remove(path);
  std::filesystem::remove(garbage);
}

// Runs of cells (majorantRuns), checked by brute force on the cloud's grids: a run's majorant
// bounds every cell majorant in its cube, exceeds the least by at most the allowance, and the
// run is maximal (one more radius would break the allowance, or the limit stops it).
TEST(Volume, MajorantRunsBoundTheirCubesAndAreMaximal) {
  const std::string path = tempPath("cloud_runs.vdb");
  writeProceduralVdb(ProceduralVolume::kCloud, unitBox(), 0.02f, 4.0f, path, "density");
  const DenseVolume v = readVdbBlock(path, "density", unitBox(), 1);
  std::filesystem::remove(path);
  for (int cell : {2, 4}) {
    const MajorantGrid g = buildMajorantGrid(v, cell);
    for (float excess : {0.0f, 0.3f}) {
      const int limit = 6;
      const MajorantRuns runs = majorantRuns(g, limit, excess);
      // The least and largest majorant over the cube of radius r about c, clipped.
      auto extent = [&](glm::ivec3 c, int r) {
        float lo = 1e30f, hi = -1e30f;
        const glm::ivec3 a = glm::max(c - r, glm::ivec3(0)), b = glm::min(c + r, g.cells - 1);
        for (int k = a.z; k <= b.z; ++k)
          for (int j = a.y; j <= b.y; ++j)
            for (int i = a.x; i <= b.x; ++i)
              lo = std::min(lo, g.at(i, j, k)), hi = std::max(hi, g.at(i, j, k));
        return std::pair{lo, hi};
      };
      int longRuns = 0, failures = 0;
      for (int k = 0; k < g.cells.z; ++k)
        for (int j = 0; j < g.cells.y; ++j)
          for (int i = 0; i < g.cells.x; ++i) {
            const std::size_t at = (static_cast<std::size_t>(k) * g.cells.y + j) * g.cells.x + i;
            const int reach = static_cast<int>(runs.reach[at]);
            const auto [lo, hi] = extent({i, j, k}, reach - 1);
            failures += !(reach >= 1 && reach <= limit);
            failures += runs.majorant[at] != hi;  // the cube's largest: a bound for all of it
            failures += hi - lo > excess;
            if (reach < limit) {
              const auto [lo2, hi2] = extent({i, j, k}, reach);
              failures += hi2 - lo2 <= excess;  // one more radius would have been allowed
            }
            longRuns += reach > 1;
          }
      EXPECT_EQ(failures, 0) << "cell " << cell << ", excess " << excess;
      EXPECT_GT(longRuns, 0) << "the cloud's empty corners form runs";
    }
  }
}

// A brick that holds no part of the volume gets a 1×1×1 block: the cost model has no chord to
// walk there (it used to draw chords forever — a 7-rank brick render of the default scene hung in
// set-up), and thin blocks still get their chords.
TEST(Volume, CostModelHandlesSingleVoxelAndThinBlocks) {
  for (glm::ivec3 size : {glm::ivec3(1), glm::ivec3(1, 1, 9), glm::ivec3(7, 1, 1)}) {
    DenseVolume v;
    v.size = size;
    v.values.assign(static_cast<std::size_t>(size.x) * size.y * size.z, 2.0f);
    const MajorantChoice chosen = chooseMajorant(v, 0.05);
    EXPECT_GE(chosen.cellVoxels, 1);
    const MajorantCost c = majorantCost(v, 1, 0.05, false);
    if (size == glm::ivec3(1)) {
      EXPECT_EQ(c.lookups, 0.0);
      EXPECT_EQ(c.cells, 0.0);
    } else {
      EXPECT_GT(c.mediumDepth, 0.0);  // chords along the one long axis
      EXPECT_GE(c.lookups, c.mediumDepth * (1.0 - 1e-9));
    }
  }
}

TEST(Volume, CostModelPicksLargeCellsForUniformMediaAndSmallOnesForSparse) {
  // Uniform: every cell's majorant is the density, so look-ups do not depend on the cell size,
  // and the whole grid is one run of equal majorants, crossed in one DDA step once its cells
  // number at most the reach limit's cube; ties go to the largest cell.
  DenseVolume uniform;
  uniform.size = glm::ivec3(64);
  uniform.values.assign(64 * 64 * 64, 1.0f);
  EXPECT_EQ(chooseMajorant(uniform, 0.05).cellVoxels, 64);
  const MajorantCost u4 = majorantCost(uniform, 4, 0.05, true),
                     u16 = majorantCost(uniform, 16, 0.05, true);
  EXPECT_NEAR(u4.lookups, u16.lookups, 1e-9);
  EXPECT_EQ(u4.cells, 1.0);
  EXPECT_EQ(u16.cells, 1.0);
  EXPECT_GT(majorantCost(uniform, 1, 0.05, true).cells, 1.0);  // 64 cells a side: more than one run
  // One dense voxel block in emptiness: the global majorant costs 100× the medium's depth, small
  // cells skip the emptiness.
  DenseVolume sparse = uniform;
  std::fill(sparse.values.begin(), sparse.values.end(), 0.0f);
  for (int k = 28; k < 36; ++k)
    for (int j = 28; j < 36; ++j)
      for (int i = 28; i < 36; ++i) sparse.values[(k * 64 + j) * 64 + i] = 100.0f;
  const MajorantChoice chosen = chooseMajorant(sparse, 0.05);
  const int cell = chosen.cellVoxels;
  EXPECT_LE(cell, 8);
  const MajorantCost global = majorantCost(sparse, 0, 0.05),
                     grid = majorantCost(sparse, cell, 0.05, chosen.runs);
  std::printf(
      "sparse block: global majorant %.3f look-ups per chord, %d-voxel cells %.3f (+%.1f "
      "steps); the medium's own depth %.3f\n",
      global.lookups, cell, grid.lookups, grid.cells, grid.mediumDepth);
  EXPECT_GT(global.lookups, 10.0 * grid.lookups);
  EXPECT_GE(grid.lookups, grid.mediumDepth);  // a majorant bounds the medium
}

// A dense block of `size` voxels from `first`, voxel size h, values f(global index).
template <class F>
DenseVolume denseOf(glm::ivec3 first, glm::ivec3 size, float h, F f) {
  DenseVolume v;
  v.first = first, v.size = size, v.voxelSize = h, v.origin = glm::vec3(0.25f, -0.5f, 1.0f);
  v.values.resize(static_cast<std::size_t>(size.x) * size.y * size.z);
  for (int k = 0; k < size.z; ++k)
    for (int j = 0; j < size.y; ++j)
      for (int i = 0; i < size.x; ++i)
        v.values[(static_cast<std::size_t>(k) * size.y + j) * size.x + i] =
            f(first + glm::ivec3(i, j, k));
  return v;
}

TEST(Downsample, KeepsConstantsAndRampsAndTheTotalDensity) {
  const float h = 0.1f;
  const glm::ivec3 first(-40, -30, -35), size(96, 80, 84);
  // Coarse samples lie where fine samples lie (world = origin + index · voxel size), so a ramp in
  // the index is kept exactly away from the block's edges, for odd and even factors.
  auto ramp = [](glm::ivec3 g) { return 2.0f + 0.01f * g.x - 0.02f * g.y + 0.005f * g.z; };
  const DenseVolume fine = denseOf(first, size, h, ramp);
  const glm::vec3 o = fine.origin;
  const Bounds clip = box(o + h * glm::vec3(-10.0f), o + h * glm::vec3(20.0f, 15.0f, 12.0f));
  for (int f : {2, 3, 4}) {
    const DenseVolume coarse = downsample(fine, f, clip);
    EXPECT_FLOAT_EQ(coarse.voxelSize, f * h);
    EXPECT_EQ(coarse.origin, fine.origin);
    for (int k = 0; k < coarse.size.z; ++k)
      for (int j = 0; j < coarse.size.y; ++j)
        for (int i = 0; i < coarse.size.x; ++i) {
          const glm::ivec3 g = coarse.first + glm::ivec3(i, j, k);
          ASSERT_NEAR(coarse.at(i, j, k), ramp(f * g), 2e-5f) << f << " " << g.x << "," << g.y;
        }
    // The coarse block covers the clip box and its ghost layer.
    const glm::vec3 lo = coarse.toStored(clip.lo), hi = coarse.toStored(clip.hi);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(lo[a], 1.0f);
      EXPECT_LE(hi[a], coarse.size[a] - 2.0f);
    }
  }
  // The total density of a blob well inside the block is kept (each fine voxel's weights over
  // the coarse samples sum to 1 per axis).
  auto blob = [](glm::ivec3 g) {
    const float r2 = static_cast<float>(g.x * g.x + g.y * g.y + g.z * g.z);
    return r2 < 100.0f ? 1.0f + 0.1f * static_cast<float>(g.x % 3) : 0.0f;
  };
  const DenseVolume blobs = denseOf(first, size, h, blob);
  double fineMass = 0.0;
  for (float v : blobs.values) fineMass += v;
  fineMass *= static_cast<double>(h) * h * h;
  const Bounds wide = box(o + h * glm::vec3(-20.0f), o + h * glm::vec3(20.0f));
  for (int f : {2, 3, 5}) {
    const DenseVolume coarse = downsample(blobs, f, wide);
    double coarseMass = 0.0;
    for (float v : coarse.values) coarseMass += v;
    coarseMass *= std::pow(static_cast<double>(coarse.voxelSize), 3.0);
    EXPECT_NEAR(coarseMass / fineMass, 1.0, 1e-5) << f;
  }
  EXPECT_EQ(downsample(fine, 1, clip).values, fine.values);
}

TEST(Volume, ControlGridRunsBoundTheirCubesAndTheModelsFollowTheMedium) {
  // A ramp along x beside a constant slab: runs of the density's spread cover the slab only,
  // each run's control and residual bounding every cell of its cube.
  DenseVolume v;
  v.size = glm::ivec3(32);
  v.values.resize(32 * 32 * 32);
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
        v.values[(k * 32 + j) * 32 + i] = i < 16 ? 1.0f : 1.0f + 0.5f * static_cast<float>(i - 16);
  const MajorantGrid bounds = buildMajorantGrid(v, 2);
  const ControlGrid g = buildControlGrid(v, 2, true, 1.0f, 1.0);
  const glm::ivec3 n = g.cells;
  auto at = [&](glm::ivec3 c) { return (static_cast<std::size_t>(c.z) * n.y + c.y) * n.x + c.x; };
  bool longRun = false;
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i) {
        const std::size_t c = at({i, j, k});
        const int r = static_cast<int>(g.reach[c]) - 1;
        longRun = longRun || r > 0;
        for (int z = std::max(k - r, 0); z <= std::min(k + r, n.z - 1); ++z)
          for (int y = std::max(j - r, 0); y <= std::min(j + r, n.y - 1); ++y)
            for (int x = std::max(i - r, 0); x <= std::min(i + r, n.x - 1); ++x) {
              const std::size_t o = at({x, y, z});
              ASSERT_LE(bounds.max[o], g.control[c] + g.residual[c] * 1.000001f);
              ASSERT_GE(bounds.min[o], g.control[c] - g.residual[c] * 1.000001f);
            }
        if (i >= 9) {
          EXPECT_EQ(g.reach[c], 1.0f) << "the ramp has no runs: cell " << i;
        }
      }
  EXPECT_TRUE(longRun) << "the constant slab is crossed in runs";
  // Unbiased raymarching's model: a uniform medium needs no look-up at any cell size, so the
  // largest cell (fewest DDA steps) wins; residual ratio tracking's variance is 0 there too.
  DenseVolume uniform;
  uniform.size = glm::ivec3(64);
  uniform.values.assign(64 * 64 * 64, 1.0f);
  EXPECT_EQ(chooseRaymarchControl(uniform, 1.0).cellVoxels, 64);
  const ControlGrid u = chooseControl(uniform, 0.05);
  EXPECT_EQ(u.cellVoxels, 64);
  EXPECT_EQ(transmittanceCost(uniform, u, 0.05).variance, 0.0);
  // The ramp: the model's variance falls as the rate rises, its look-ups grow with it.
  const TransmittanceCost k1 =
      transmittanceCost(v, buildControlGrid(v, 2, false, 1.0f, 0.05), 0.05);
  const TransmittanceCost k8 =
      transmittanceCost(v, buildControlGrid(v, 2, false, 8.0f, 0.05), 0.05);
  EXPECT_LT(k8.variance, k1.variance);
  EXPECT_GT(k8.lookups, k1.lookups);
  EXPECT_GT(raymarchControlCost(v, buildControlGrid(v, 1, false, 1.0f, 0.0), 1.0), 0.0);
}

}  // namespace
}  // namespace cl
