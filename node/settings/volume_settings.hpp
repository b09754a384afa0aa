#pragma once
// The config's [volume] table: the participating medium (thesis 3.1, 3.2), with defaults and
// ranges, documented in configs/README.md.
#include <glm/vec3.hpp>

#include <string>

#include "core/enum_table.hpp"

namespace cl {

enum class VolumeSource { kNone, kFile, kBox, kRamp, kShell, kCloud };
enum class FreePathSampler { kRaymarch = 1, kWoodcock = 2, kMajorantGrid = 3 };
// Runs of equal majorants crossed in one DDA step (node/scene/majorant_grid.hpp): chosen by the
// cost model, or forced.
enum class MajorantRunMode { kAuto, kOn, kOff };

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

struct VolumeSettings {
  VolumeSource source = VolumeSource::kNone;  // volume.type
  std::string file;                           // OpenVDB file (type "file"), resolved path
  std::string grid = "density";               // float grid in the file
  glm::vec3 lo{-1.0f}, hi{1.0f};              // world box of a procedural volume
  float voxelSize = 0.05f;                    // procedural voxel size, world units
  float density = 1.0f;                       // procedural peak density
  float extinction = 1.0f;                    // σ_t per unit density, per world unit
  glm::vec3 albedo{0.9f};                     // single-scattering albedo σ_s/σ_t, [0, 1]
  float g = 0.3f;                             // Henyey–Greenstein asymmetry, (-1, 1)
  glm::vec3 emission{0.0f};                   // radiance emitted where the medium absorbs
  FreePathSampler sampler = FreePathSampler::kMajorantGrid;
  float step = 0.0f;   // raymarch step, world units; 0: the voxel size
  int cellVoxels = 0;  // majorant cell edge in voxels; 0: chosen by the cost model
  MajorantRunMode runs = MajorantRunMode::kAuto;  // volume.majorant_runs
  int samples = 16;                               // paths per pixel
  int bounces = 16;         // scattering events per path at most (1: single scattering)
  int seed = 1;             // of the per-pixel random streams
  int lightMapSize = 128;   // light-space optical-depth map, texels per side
  int lightMapSlices = 64;  // its slices along the light

  [[nodiscard]] bool enabled() const { return source != VolumeSource::kNone; }
};

}  // namespace cl
