#pragma once
// The participating medium on the GPU (thesis 3.1, 3.2): the config's [volume] table fills
// VolumeSettings (node/settings/volume_settings.hpp); VolumeBlock mirrors
// shaders/common/volume_params.glsl (std140, binding 4).
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "node/settings/volume_settings.hpp"

namespace cl {

struct alignas(16) VolumeBlock {
  glm::vec4 worldToTexel{0.0f};  // xyz: texel coordinate of the world origin, w: 1 / voxel size
  glm::vec4 texels{0.0f};        // xyz: density texels along x, y, z; w: majorant cell (texels)
  glm::vec4 boxLo{0.0f};         // xyz: the world box traced (volume ∩ brick); w: σ_t scale
  glm::vec4 boxHi{0.0f};         // w: the global majorant σ̄ (extinction units)
  glm::vec4 albedo{0.0f};        // rgb: single-scattering albedo; w: HG g
  glm::vec4 emission{0.0f};      // rgb: emission; w: raymarch step (world)
  glm::ivec4 cells{0};           // xyz: majorant cells; w: 0 tile mode, 1 + brick in brick mode
  glm::ivec4 counts{0};          // x: max bounces, y: seed, z: first sample of the batch, w: batch
  glm::ivec4 controlCells{0};    // xyz: control cells (residual ratio tracking)
  glm::vec4 control{0.0f};       // x: control cell edge (texels), y: residual rate k
  glm::mat4 lightMap{1.0f};      // world → light-map texture coordinates [0, 1]³
  glm::ivec4 samples{0};         // x: samples a pixel takes in all, y: camera T at one in y
};
static_assert(sizeof(VolumeBlock) == 11 * 16 + 64, "std140 layout of VolumeParams");
inline constexpr unsigned kVolumeParamsBinding = 4;

}  // namespace cl
