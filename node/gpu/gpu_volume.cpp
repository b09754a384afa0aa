#include "node/gpu/gpu_volume.hpp"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "node/gl/check.hpp"
#include "node/scene/control_grid.hpp"

namespace cl {

namespace {

// World → light-map coordinates over `whole`: w along the sun's rays (0 on the sun side), u and v
// across them, each spanning the box's projection.
glm::mat4 lightMapMatrix(const Bounds& whole, const glm::vec3& sun, glm::mat4& inverse,
                         float& depthSpan) {
  const glm::vec3 w = -glm::normalize(sun);
  const glm::vec3 helper = std::abs(w.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(helper, w)), v = glm::cross(w, u);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 p((c & 1) ? whole.hi.x : whole.lo.x, (c & 2) ? whole.hi.y : whole.lo.y,
                      (c & 4) ? whole.hi.z : whole.lo.z);
    const glm::vec3 q(glm::dot(p, u), glm::dot(p, v), glm::dot(p, w));
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
  const glm::vec3 span = glm::max(hi - lo, glm::vec3(1e-6f));
  depthSpan = span.z;
  // Rows of the matrix: (dot(p, axis) − lo) / span.
  glm::mat4 m(0.0f);
  const std::array<glm::vec3, 3> axes = {u, v, w};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c][r] = axes[r][c] / span[r];
    m[3][r] = -lo[r] / span[r];
  }
  m[3][3] = 1.0f;
  inverse = glm::inverse(m);
  return m;
}

}  // namespace

GpuVolume::GpuVolume(const VolumeSettings& settings, const VolumeData& data,
                     const glm::vec3& sunDirection)
    : settings_(settings),
      voxelSize_(data.block.voxelSize),
      params_(gl::Buffer::create()),
      counters_(gl::Buffer::create()) {
  const DenseVolume& v = data.block;
  const double opticalPerVoxel = static_cast<double>(settings.extinction) * v.voxelSize;
  const MajorantChoice choice =
      chooseMajorant(v, opticalPerVoxel, settings.cellVoxels, settings.runs);
  cellVoxels_ = choice.cellVoxels;
  runs_ = choice.runs;
  const MajorantGrid& grid = choice.grid;
  const float globalMax =
      v.values.empty() ? 0.0f : *std::max_element(v.values.begin(), v.values.end());

  VolumeBlock& b = block_;
  b.worldToTexel =
      glm::vec4(-v.origin / v.voxelSize - glm::vec3(v.first) + 0.5f, 1.0f / v.voxelSize);
  b.texels = glm::vec4(glm::vec3(v.size), static_cast<float>(cellVoxels_));
  b.boxLo = glm::vec4(data.traced.lo, settings.extinction);
  b.boxHi = glm::vec4(data.traced.hi, settings.extinction * globalMax);
  b.albedo = glm::vec4(settings.albedo, settings.g);
  b.emission = glm::vec4(settings.emission, settings.step > 0.0f ? settings.step : v.voxelSize);
  b.cells = glm::ivec4(grid.cells, data.brickMode ? 1 + data.brick : 0);
  brickMode_ = data.brickMode;
  b.counts = glm::ivec4(settings.bounces, settings.seed, 0, 1);
  b.samples = glm::ivec4(settings.samples, settings.cameraTransmittanceEvery(), 0, 0);
  b.lightMap = lightMapMatrix(data.whole, sunDirection, mapToWorld_, lightDepth_);
  if (controlGrid()) {
    // One control grid for both estimators: unbiased raymarching's where either uses it (plain
    // cells; residual ratio tracking then gets the model's rate at that cell), else residual
    // ratio tracking's.
    const auto uses = [&](TransmittanceEstimator e) {
      return settings.transmittance == e || settings.shadowTransmittance == e;
    };
    ControlGrid control;
    if (uses(TransmittanceEstimator::kUnbiasedRaymarch)) {
      control = chooseRaymarchControl(v, b.emission.w / v.voxelSize, settings.controlCellVoxels);
      if (uses(TransmittanceEstimator::kResidual))
        control.rate = chooseControl(v, opticalPerVoxel, control.cellVoxels, MajorantRunMode::kOff,
                                     settings.residualRate)
                           .rate;
    } else {
      control = chooseControl(v, opticalPerVoxel, settings.controlCellVoxels, settings.runs,
                              settings.residualRate);
    }
    controlRuns_ = control.runs;
    b.controlCells = glm::ivec4(control.cells, 0);
    b.control = glm::vec4(static_cast<float>(control.cellVoxels), control.rate, 0.0f, 0.0f);
    std::vector<float> cells(3 * control.control.size());
    for (std::size_t c = 0; c < control.control.size(); ++c) {
      cells[3 * c] = control.control[c];
      cells[3 * c + 1] = control.residual[c];
      cells[3 * c + 2] = control.reach[c];
    }
    control_ = gl::makeTexture3D(control.cells.x, control.cells.y, control.cells.z, GL_NEAREST,
                                 cells.data(), 3);
  }
  glNamedBufferStorage(params_.id(), sizeof(VolumeBlock), &block_, GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(counters_.id(), 10 * sizeof(std::uint32_t), nullptr,
                       GL_DYNAMIC_STORAGE_BIT | GL_MAP_READ_BIT);
  clearCounters();

  density_ = gl::makeTexture3D(v.size.x, v.size.y, v.size.z, GL_LINEAR, v.values.data());
  // Per cell the majorant and lower bound of its run and the run's reach, one fetch for all.
  std::vector<float> cells(3 * grid.max.size());
  for (std::size_t c = 0; c < grid.max.size(); ++c) {
    cells[3 * c] = choice.walk.majorant[c];
    cells[3 * c + 1] = choice.walk.reach[c];
    // Less a relative 2⁻²⁰: a filtered fetch's rounding cannot fall below the bound, so a
    // tentative collision taken as real under it is one the look-up would take.
    cells[3 * c + 2] = choice.walk.minimum[c] * (1.0f - 0x1p-20f);
  }
  majorant_ =
      gl::makeTexture3D(grid.cells.x, grid.cells.y, grid.cells.z, GL_NEAREST, cells.data(), 3);
  gl::checkGl("uploading the volume");
}

bool GpuVolume::controlGrid() const {
  return settings_.sampler != FreePathSampler::kRaymarch &&
         (usesControlGrid(settings_.transmittance) ||
          usesControlGrid(settings_.shadowTransmittance));
}

gl::Defines GpuVolume::defines() const {
  return {{"VOLUME_SAMPLER", std::to_string(static_cast<int>(settings_.sampler))},
          {"MAJORANT_RUNS", runs_ ? "1" : "0"},
          {"CAMERA_TRANSMITTANCE", std::to_string(static_cast<int>(settings_.transmittance))},
          {"SHADOW_TRANSMITTANCE", std::to_string(static_cast<int>(settings_.shadowTransmittance))},
          {"CONTROL_RUNS", controlRuns_ ? "1" : "0"},
          {"FORCED_CAMERA", settings_.forcedCollision ? "1" : "0"},  // off for the raymarch
          {"BRICK_MODE", brickMode_ ? "1" : "0"}};
}

void GpuVolume::bind() const {
  glBindBufferBase(GL_UNIFORM_BUFFER, kVolumeParamsBinding, params_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, counters_.id());
  glBindTextureUnit(6, density_.id());
  glBindTextureUnit(7, majorant_.id());
  if (control_.id() != 0) glBindTextureUnit(10, control_.id());
}

void GpuVolume::setSeed(int seed) {
  block_.counts.y = seed;
  uploadCounts();
}

void GpuVolume::setBatch(int first, int count) {
  block_.counts.z = first;
  block_.counts.w = count;
  uploadCounts();
}

void GpuVolume::uploadCounts() const {
  glNamedBufferSubData(params_.id(), offsetof(VolumeBlock, counts), sizeof(glm::ivec4),
                       &block_.counts);
}

void GpuVolume::clearCounters() const {
  const std::uint32_t zero = 0;
  glClearNamedBufferData(counters_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
}

VolumeCounters GpuVolume::readCounters() const {
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::uint32_t raw[10];
  glGetNamedBufferSubData(counters_.id(), 0, sizeof(raw), raw);
  auto at = [&](int i) { return (static_cast<std::uint64_t>(raw[2 * i + 1]) << 32) | raw[2 * i]; };
  return {at(0), at(1), at(2), at(3), at(4)};
}

}  // namespace cl
