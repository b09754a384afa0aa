#pragma once
// Parameters of the participating medium (thesis 3.1, 3.2): the config's [volume] table fills
// VolumeSettings (defaults and ranges below, documented in configs/README.md); VolumeBlock mirrors
// shaders/common/volume_params.glsl (std140, binding 4).
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <string>

namespace cl {

enum class VolumeSource { kNone, kFile, kBox, kRamp, kShell, kCloud };
enum class FreePathSampler { kRaymarch = 1, kWoodcock = 2, kMajorantGrid = 3 };
// Runs of equal majorants crossed in one DDA step (node/scene/majorant_grid.hpp): chosen by the
// cost model, or forced.
enum class MajorantRunMode { kAuto, kOn, kOff };

[[nodiscard]] std::string volumeSourceName(VolumeSource s);
[[nodiscard]] VolumeSource volumeSourceFromName(const std::string& name);  // InternalError if not
[[nodiscard]] std::string samplerName(FreePathSampler s);
[[nodiscard]] FreePathSampler samplerFromName(const std::string& name);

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

struct alignas(16) VolumeBlock {
  glm::vec4 worldToTexel{0.0f};  // xyz: texel coordinate of the world origin, w: 1 / voxel size
  glm::vec4 texels{0.0f};        // xyz: density texels along x, y, z; w: majorant cell (texels)
  glm::vec4 boxLo{0.0f};         // xyz: the world box traced (volume ∩ brick); w: σ_t scale
  glm::vec4 boxHi{0.0f};         // w: the global majorant σ̄ (extinction units)
  glm::vec4 albedo{0.0f};        // rgb: single-scattering albedo; w: HG g
  glm::vec4 emission{0.0f};      // rgb: emission; w: raymarch step (world)
  glm::ivec4 cells{0};           // xyz: majorant cells; w: 0 tile mode, 1 + brick in brick mode
  glm::ivec4 counts{0};          // x: max bounces, y: seed, z: first sample of the batch, w: batch
  glm::mat4 lightMap{1.0f};      // world → light-map texture coordinates [0, 1]³
};
static_assert(sizeof(VolumeBlock) == 8 * 16 + 64, "std140 layout of VolumeParams");
inline constexpr unsigned kVolumeParamsBinding = 4;

}  // namespace cl
