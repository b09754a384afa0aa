#include "node/scene/volume.hpp"

#include <openvdb/openvdb.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>

#include "core/check.hpp"
#include "core/errors.hpp"

namespace cl {

namespace {

void initialiseOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// Value noise on the integer lattice (a hash per corner), trilinear between corners.
float latticeValue(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^
                    static_cast<std::uint32_t>(y) * 19349663u ^
                    static_cast<std::uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffffu) / 16777215.0f;
}

float valueNoise(const glm::vec3& p) {
  const glm::vec3 f = glm::floor(p), t = p - f;
  const int x = static_cast<int>(f.x), y = static_cast<int>(f.y), z = static_cast<int>(f.z);
  auto lerp = [](float a, float b, float s) { return a + (b - a) * s; };
  const float c00 = lerp(latticeValue(x, y, z), latticeValue(x + 1, y, z), t.x);
  const float c10 = lerp(latticeValue(x, y + 1, z), latticeValue(x + 1, y + 1, z), t.x);
  const float c01 = lerp(latticeValue(x, y, z + 1), latticeValue(x + 1, y, z + 1), t.x);
  const float c11 = lerp(latticeValue(x, y + 1, z + 1), latticeValue(x + 1, y + 1, z + 1), t.x);
  return lerp(lerp(c00, c10, t.y), lerp(c01, c11, t.y), t.z);
}

}  // namespace

float DenseVolume::trilinearStored(const glm::vec3& u) const {
  const glm::vec3 f = glm::floor(u), t = u - f;
  const int x = static_cast<int>(f.x), y = static_cast<int>(f.y), z = static_cast<int>(f.z);
  auto value = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= size.x || j >= size.y || k >= size.z) return 0.0f;
    return at(i, j, k);
  };
  float sum = 0.0f;
  for (int dz = 0; dz <= 1; ++dz)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dx = 0; dx <= 1; ++dx)
        sum += (dx ? t.x : 1.0f - t.x) * (dy ? t.y : 1.0f - t.y) * (dz ? t.z : 1.0f - t.z) *
               value(x + dx, y + dy, z + dz);
  return sum;
}

namespace {

// One axis of downsample(): `in` (size `inSize`, first index `inFirst`) to `outSize` samples
// from `outFirst` along `axis`, the other axes unchanged.
std::vector<float> downsampleAxis(const std::vector<float>& in, glm::ivec3 inSize,
                                  glm::ivec3 inFirst, int axis, int outFirst, int outSize,
                                  int factor) {
  glm::ivec3 outDims = inSize;
  outDims[axis] = outSize;
  const std::size_t stride = axis == 0   ? 1
                             : axis == 1 ? static_cast<std::size_t>(inSize.x)
                                         : static_cast<std::size_t>(inSize.x) * inSize.y;
  const int half = factor / 2;
  const bool even = factor % 2 == 0;
  std::vector<float> out(static_cast<std::size_t>(outDims.x) * outDims.y * outDims.z);
  for (int k = 0; k < outDims.z; ++k)
    for (int j = 0; j < outDims.y; ++j)
      for (int i = 0; i < outDims.x; ++i) {
        glm::ivec3 at(i, j, k);
        const int centre = factor * (outFirst + at[axis]) - inFirst[axis];  // stored fine index
        at[axis] = 0;
        const std::size_t base =
            (static_cast<std::size_t>(at.z) * inSize.y + at.y) * inSize.x + at.x;
        double sum = 0.0;
        for (int d = -half; d <= half; ++d) {
          const int s = centre + d;
          if (s < 0 || s >= inSize[axis]) continue;
          const double w = even && (d == -half || d == half) ? 0.5 : 1.0;
          sum += w * in[base + static_cast<std::size_t>(s) * stride];
        }
        out[(static_cast<std::size_t>(k) * outDims.y + j) * outDims.x + i] =
            static_cast<float>(sum / factor);
      }
  return out;
}

}  // namespace

DenseVolume downsample(const DenseVolume& fine, int factor, const Bounds& clip, int ghost) {
  CL_CHECK_GE(factor, 1);
  if (factor == 1) return fine;
  DenseVolume out;
  out.voxelSize = fine.voxelSize * static_cast<float>(factor);
  out.origin = fine.origin;
  const glm::vec3 lo = (clip.lo - out.origin) / out.voxelSize;
  const glm::vec3 hi = (clip.hi - out.origin) / out.voxelSize;
  out.first = glm::ivec3(glm::floor(lo)) - ghost;
  out.size = glm::ivec3(glm::ceil(hi)) + ghost - out.first + 1;
  std::vector<float> values = fine.values;
  glm::ivec3 size = fine.size;
  for (int axis = 0; axis < 3; ++axis) {  // each pass reads its own axis in fine indices
    values =
        downsampleAxis(values, size, fine.first, axis, out.first[axis], out.size[axis], factor);
    size[axis] = out.size[axis];
  }
  out.values = std::move(values);
  return out;
}

namespace {

// The procedural grid over `bounds`, its voxels only where they fall in `clip` (grown by
// `ghost` voxels): what a rank needs of it, computed through the same grid type as a file's.
openvdb::FloatGrid::Ptr proceduralGrid(ProceduralVolume kind, const Bounds& bounds, float voxelSize,
                                       float density, const std::string& gridName,
                                       const Bounds& clip, int ghost) {
  initialiseOpenVdb();
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxelSize));
  grid->setName(gridName);
  auto accessor = grid->getAccessor();
  glm::ivec3 lo(glm::floor(bounds.lo / voxelSize)), hi(glm::ceil(bounds.hi / voxelSize));
  if (!clip.empty()) {
    lo = glm::max(lo, glm::ivec3(glm::floor(clip.lo / voxelSize)) - ghost - 1);
    hi = glm::min(hi, glm::ivec3(glm::ceil(clip.hi / voxelSize)) + ghost + 1);
  }
  const glm::vec3 centre = bounds.center(), half = 0.5f * (bounds.hi - bounds.lo);
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i) {
        const glm::vec3 p = glm::vec3(i, j, k) * voxelSize;
        if (glm::any(glm::lessThan(p, bounds.lo)) || glm::any(glm::greaterThan(p, bounds.hi)))
          continue;
        const glm::vec3 q = (p - centre) / half;  // [-1, 1]³
        float v = 0.0f;
        switch (kind) {
          case ProceduralVolume::kHomogeneousBox:
            v = density;
            break;
          case ProceduralVolume::kLinearRamp:  // 0 at the low x face, `density` at the high one
            v = density * (p.x - bounds.lo.x) / (bounds.hi.x - bounds.lo.x);
            break;
          case ProceduralVolume::kThinShell: {  // a shell 10 % of the radius thick
            const float r = glm::length(q);
            v = r > 0.85f && r < 0.95f ? density : 0.0f;
            break;
          }
          case ProceduralVolume::kCloud: {
            // fBm, four octaves, above a threshold that falls towards the centre, inside an
            // ellipsoid window that reaches 0 before the box's faces (no straight edges).
            float n = 0.0f, amplitude = 0.5f, frequency = 2.0f;
            for (int o = 0; o < 4; ++o, amplitude *= 0.5f, frequency *= 2.0f)
              n += amplitude * valueNoise(q * frequency + glm::vec3(17.0f * o));
            const float r = glm::length(q);
            float window = std::clamp((0.95f - r) / 0.5f, 0.0f, 1.0f);
            window = window * window * (3.0f - 2.0f * window);
            v = density * 3.0f * std::max(0.0f, n - 0.55f + 0.35f * window) * window;
            break;
          }
        }
        if (v > 0.0f) accessor.setValue(openvdb::Coord(i, j, k), v);
      }
  return grid;
}

// The dense block of `grid` covering `clip` plus `ghost` voxels each side. `label` names the file
// (or the procedural) in messages.
DenseVolume denseBlock(const openvdb::FloatGrid& grid, const Bounds& clip, int ghost,
                       const std::string& label) {
  const std::string gridName = grid.getName();
  const auto& transform = grid.transform();
  if (!transform.isLinear() || !transform.hasUniformScale())
    throw InputError(label + ": grid '" + gridName + "' needs a uniform linear transform");
  DenseVolume out;
  out.voxelSize = static_cast<float>(transform.voxelSize()[0]);
  const openvdb::Vec3d o = transform.indexToWorld(openvdb::Vec3d(0.0));
  out.origin =
      glm::vec3(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  const glm::ivec3 lo = glm::ivec3(glm::floor((clip.lo - out.origin) / out.voxelSize)) - ghost;
  const glm::ivec3 hi = glm::ivec3(glm::ceil((clip.hi - out.origin) / out.voxelSize)) + ghost;
  out.first = lo;
  out.size = hi - lo + 1;
  out.values.resize(static_cast<std::size_t>(out.size.x) * out.size.y * out.size.z);
  const auto accessor = grid.getConstAccessor();
  std::size_t n = 0;
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i, ++n) {
        const float v = accessor.getValue(openvdb::Coord(i, j, k));
        if (!std::isfinite(v) || v < 0.0f)
          throw InputError(label + ": grid '" + gridName + "' has density " + std::to_string(v) +
                           " at voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                           std::to_string(k) + "): densities must be finite and ≥ 0");
        out.values[n] = v;
      }
  return out;
}

ProceduralVolume proceduralKind(VolumeSource s) {
  switch (s) {
    case VolumeSource::kBox:
      return ProceduralVolume::kHomogeneousBox;
    case VolumeSource::kRamp:
      return ProceduralVolume::kLinearRamp;
    case VolumeSource::kShell:
      return ProceduralVolume::kThinShell;
    case VolumeSource::kCloud:
      return ProceduralVolume::kCloud;
    default:
      throw InternalError("not a procedural volume");
  }
}

void openGridFile(const std::string& path, const std::string& gridName, openvdb::io::File& file) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": volume file not found");
  try {
    file.open();
  } catch (const openvdb::Exception& e) {
    throw InputError(path + ": cannot read the OpenVDB file (" + e.what() + ")");
  }
  if (!file.hasGrid(gridName)) {
    file.close();
    throw InputError(path + ": no grid named '" + gridName + "'");
  }
}

}  // namespace

void writeProceduralVdb(ProceduralVolume kind, const Bounds& bounds, float voxelSize, float density,
                        const std::string& path, const std::string& gridName) {
  const openvdb::FloatGrid::Ptr grid =
      proceduralGrid(kind, bounds, voxelSize, density, gridName, Bounds{}, 0);
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

void writeDenseVdb(const DenseVolume& volume, const std::string& path,
                   const std::string& gridName) {
  initialiseOpenVdb();
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setName(gridName);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  // Index (0, 0, 0) at the world origin, as the procedurals: the block's origin must lie on a
  // multiple of the voxel size from it.
  grid->setTransform(openvdb::math::Transform::createLinearTransform(volume.voxelSize));
  const glm::ivec3 shift(glm::round(volume.origin / volume.voxelSize));
  auto accessor = grid->getAccessor();
  for (int k = 0; k < volume.size.z; ++k)
    for (int j = 0; j < volume.size.y; ++j)
      for (int i = 0; i < volume.size.x; ++i) {
        const float v = volume.at(i, j, k);
        const glm::ivec3 c = shift + volume.first + glm::ivec3(i, j, k);
        if (v != 0.0f) accessor.setValue(openvdb::Coord(c.x, c.y, c.z), v);
      }
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

DenseVolume readVdbBlock(const std::string& path, const std::string& gridName, const Bounds& clip,
                         int ghost) {
  initialiseOpenVdb();
  openvdb::GridBase::Ptr base;
  openvdb::io::File file(path);
  openGridFile(path, gridName, file);
  try {
    // The file is opened with delayed loading (File::open's default): readGrid reads the tree's
    // topology, and a leaf's voxel values only when the block below first touches it — so only
    // the clip box (plus the ghost layer) is read. Not readGrid(name, bbox): its clipped read
    // replaces non-finite values (a NaN came back as its neighbours' 1.0), which must be
    // reported, not hidden.
    base = file.readGrid(gridName);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw InputError(path + ": cannot read the OpenVDB file (" + e.what() + ")");
  }
  const openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid)
    throw InputError(path + ": grid '" + gridName + "' is " + base->valueType() + ", not float");
  return denseBlock(*grid, clip, ghost, path);
}

VolumeExtent volumeExtent(const VolumeSettings& settings) {
  VolumeExtent e;
  if (settings.source != VolumeSource::kFile) {
    e.voxelSize = settings.voxelSize;
    e.bounds.extend(settings.lo - settings.voxelSize);
    e.bounds.extend(settings.hi + settings.voxelSize);
    return e;
  }
  initialiseOpenVdb();
  const std::string& path = settings.file;
  openvdb::io::File file(path);
  openGridFile(path, settings.grid, file);
  try {
    const openvdb::GridBase::Ptr meta = file.readGridMetadata(settings.grid);
    file.close();
    if (meta->valueType() != "float")
      throw InputError(path + ": grid '" + settings.grid + "' is " + meta->valueType() +
                       ", not float");
    const auto& transform = meta->transform();
    if (!transform.isLinear() || !transform.hasUniformScale())
      throw InputError(path + ": grid '" + settings.grid + "' needs a uniform linear transform");
    e.voxelSize = static_cast<float>(transform.voxelSize()[0]);
    const auto lo = meta->metaValue<openvdb::Vec3i>(openvdb::GridBase::META_FILE_BBOX_MIN);
    const auto hi = meta->metaValue<openvdb::Vec3i>(openvdb::GridBase::META_FILE_BBOX_MAX);
    // Trilinear look-ups reach one voxel beyond the active ones (where they fall to 0).
    for (const openvdb::Vec3d corner : {openvdb::Vec3d(lo.x() - 1, lo.y() - 1, lo.z() - 1),
                                        openvdb::Vec3d(hi.x() + 1, hi.y() + 1, hi.z() + 1)}) {
      const openvdb::Vec3d w = transform.indexToWorld(corner);
      e.bounds.extend(glm::vec3(static_cast<float>(w.x()), static_cast<float>(w.y()),
                                static_cast<float>(w.z())));
    }
  } catch (const openvdb::Exception& ex) {
    throw InputError(path + ": cannot read the grid '" + settings.grid + "' (" + ex.what() + ")");
  }
  if (e.bounds.empty() || glm::any(glm::lessThanEqual(e.bounds.hi, e.bounds.lo)))
    throw InputError(path + ": grid '" + settings.grid + "' has no active voxels");
  return e;
}

DenseVolume loadVolumeBlock(const VolumeSettings& settings, const Bounds& clip, int ghost) {
  if (settings.source == VolumeSource::kFile)
    return readVdbBlock(settings.file, settings.grid, clip, ghost);
  const Bounds box{settings.lo, settings.hi};
  const openvdb::FloatGrid::Ptr grid =
      proceduralGrid(proceduralKind(settings.source), box, settings.voxelSize, settings.density,
                     "density", clip, ghost);
  return denseBlock(*grid, clip, ghost, "procedural " + kVolumeSources.name(settings.source));
}

}  // namespace cl
