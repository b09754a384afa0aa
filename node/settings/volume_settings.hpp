#pragma once
// The config's [volume] table: the participating medium (thesis 3.1, 3.2), with defaults and
// ranges, documented in configs/README.md.
#include <glm/vec3.hpp>

#include <string>

#include "core/enum_table.hpp"
#include "core/range.hpp"

namespace cl {

enum class VolumeSource { kNone, kFile, kBox, kRamp, kShell, kCloud };
enum class FreePathSampler { kRaymarch = 1, kWoodcock = 2, kMajorantGrid = 3 };
// Runs of equal majorants crossed in one DDA step (node/scene/majorant_grid.hpp): chosen by the
// cost model, or forced.
enum class MajorantRunMode { kAuto, kOn, kOff };
// The transmittance estimator of the woodcock and majorant-grid samplers (raymarch sums its
// quadrature): ratio tracking against the sampler's majorant(s), residual ratio tracking against
// a control grid (node/scene/control_grid.hpp), unbiased raymarching on the control grid
// (shaders/common/freepath.glsl), or the track-length estimator (1 if a free path sampled by
// the sampler leaves the segment, else 0).
enum class TransmittanceEstimator {
  kRatio = 1,
  kResidual = 2,
  kUnbiasedRaymarch = 3,
  kTrackLength = 4
};
// Whether the estimator reads the control grid.
[[nodiscard]] constexpr bool usesControlGrid(TransmittanceEstimator e) {
  return e == TransmittanceEstimator::kResidual || e == TransmittanceEstimator::kUnbiasedRaymarch;
}

inline constexpr EnumTable<VolumeSource, 6> kVolumeSources{"volume type",
                                                           {{{VolumeSource::kNone, "none"},
                                                             {VolumeSource::kFile, "file"},
                                                             {VolumeSource::kBox, "box"},
                                                             {VolumeSource::kRamp, "ramp"},
                                                             {VolumeSource::kShell, "shell"},
                                                             {VolumeSource::kCloud, "cloud"}}}};
inline constexpr EnumTable<FreePathSampler, 3> kFreePathSamplers{
    "free-path sampler",
    {{{FreePathSampler::kRaymarch, "raymarch"},
      {FreePathSampler::kWoodcock, "woodcock"},
      {FreePathSampler::kMajorantGrid, "majorant-grid"}}}};
inline constexpr EnumTable<MajorantRunMode, 3> kMajorantRunModes{
    "majorant-run mode",
    {{{MajorantRunMode::kAuto, "auto"},
      {MajorantRunMode::kOn, "on"},
      {MajorantRunMode::kOff, "off"}}}};

inline constexpr EnumTable<TransmittanceEstimator, 4> kTransmittanceEstimators{
    "transmittance estimator",
    {{{TransmittanceEstimator::kRatio, "ratio"},
      {TransmittanceEstimator::kResidual, "residual"},
      {TransmittanceEstimator::kUnbiasedRaymarch, "unbiased-raymarch"},
      {TransmittanceEstimator::kTrackLength, "track-length"}}}};

// What brick mode computes of the medium (docs/exactness.md): multiple scattering with paths and
// shadow rays forwarded between the ranks' bricks (node/frame/forward_rounds.hpp), or each brick's
// single scattering joined with over (the sun across the other bricks from the light map).
enum class BrickScattering { kForward, kSingle };
inline constexpr EnumTable<BrickScattering, 2> kBrickScatterings{
    "brick scattering",
    {{{BrickScattering::kForward, "forward"}, {BrickScattering::kSingle, "single"}}}};

// Where brick mode's forwarded deposits are summed: on the rank that computes them, into a
// frame-sized accumulation joined by the compositor's sum; or sent, an item's sum a record, to
// the rank whose band holds the pixel (with the paths each round).
enum class BrickDeposits { kSum, kOwner };
inline constexpr EnumTable<BrickDeposits, 2> kBrickDepositModes{
    "brick deposits", {{{BrickDeposits::kSum, "sum"}, {BrickDeposits::kOwner, "owner"}}}};

struct VolumeSettings {
  VolumeSource source = VolumeSource::kNone;  // volume.type
  std::string file;                           // OpenVDB file (type "file"), resolved path
  std::string grid = "density";               // float grid in the file
  glm::vec3 lo{-1.0f}, hi{1.0f};              // world box of a procedural volume
  static constexpr Range kBoxRange{-kUnbounded, kUnbounded};
  // Procedural voxel size, world units: by default the box's longest edge / 64, in
  // (longest / 8192, longest] — a range of the box, so it is checked where the box is known.
  float voxelSize = 0.05f;
  float density = 1.0f;  // procedural peak density
  static constexpr Range kDensityRange{0, 1e6};
  float extinction = 1.0f;  // σ_t per unit density, per world unit
  static constexpr Range kExtinctionRange{0, 1e6};
  glm::vec3 albedo{0.9f};  // single-scattering albedo σ_s/σ_t
  static constexpr Range kAlbedoRange{0, 1};
  float g = 0.3f;  // Henyey–Greenstein asymmetry
  static constexpr Range kGRange{-0.99, 0.99};
  glm::vec3 emission{0.0f};  // radiance emitted where the medium absorbs
  static constexpr Range kEmissionRange{0, 1e4};
  FreePathSampler sampler = FreePathSampler::kMajorantGrid;
  float step = 0.0f;  // raymarch step, world units; 0: the voxel size
  static constexpr Range kStepRange{0, 1e4};
  int cellVoxels = 0;  // majorant cell edge in voxels; 0: chosen by the cost model
  static constexpr Range kCellVoxelsRange{0, 256};
  MajorantRunMode runs = MajorantRunMode::kAuto;  // volume.majorant_runs (both grids)
  // volume.transmittance (camera rays), volume.shadow_transmittance (next-event estimation)
  TransmittanceEstimator transmittance = TransmittanceEstimator::kUnbiasedRaymarch;
  TransmittanceEstimator shadowTransmittance = TransmittanceEstimator::kRatio;
  // Tile mode and brick mode's single scattering: the camera ray's transmittance estimated at
  // one sample in every `transmittanceEvery` of a pixel, weighted by the samples it stands for
  // (volume.transmittance_every); 0: 16 for unbiased-raymarch, whose variance is orders below a
  // path's, 1 (every sample) for the Poisson and track-length estimators.
  int transmittanceEvery = 0;
  static constexpr Range kTransmittanceEveryRange{0, 65536};
  [[nodiscard]] int cameraTransmittanceEvery() const {
    if (transmittanceEvery > 0) return transmittanceEvery;
    return transmittance == TransmittanceEstimator::kUnbiasedRaymarch ? 16 : 1;
  }
  // Tile mode and brick mode's single scattering, woodcock and majorant-grid: a camera path's
  // free path forced to have a tentative collision on the camera segment, its throughput the
  // probability 1 − e^−M of one (M: the segment's majorant optical depth) — unbiased, and far
  // less noise where the medium is thin (volume.forced_collision).
  bool forcedCollision = true;
  int controlCellVoxels = 0;  // control cell edge in voxels (volume.control_cell); 0: cost model
  float residualRate = 0.0f;  // residual samples per unit bound (volume.residual_rate); 0: model
  static constexpr Range kResidualRateRange{0, 256};
  int samples = 16;  // paths per pixel
  static constexpr Range kSamplesRange{1, 65536};
  int bounces = 16;  // scattering events per path at most (1: single scattering)
  static constexpr Range kBouncesRange{1, 1024};
  BrickScattering brickScattering = BrickScattering::kForward;  // volume.brick_scattering
  BrickDeposits brickDeposits = BrickDeposits::kSum;            // volume.brick_deposits
  int seed = 1;                                                 // of the per-pixel random streams
  static constexpr Range kSeedRange{0, 1073741824};
  int lightMapSize = 128;  // light-space optical-depth map, texels per side
  static constexpr Range kLightMapSizeRange{8, 1024};
  int lightMapSlices = 64;  // its slices along the light
  static constexpr Range kLightMapSlicesRange{2, 512};

  [[nodiscard]] bool enabled() const { return source != VolumeSource::kNone; }
};

}  // namespace cl
