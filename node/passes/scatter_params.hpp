#pragma once
// Parameters of the light-shaft pass (thesis 1.2: single scattering of the sun in a homogeneous
// medium, from the shadow map, with interleaved sampling): the config's [fog] table fills
// FogSettings (node/settings/fog_settings.hpp); FogBlock mirrors
// shaders/common/fog_params.glsl (std140, binding 2).
#include <glm/vec4.hpp>

#include "node/settings/fog_settings.hpp"

namespace cl {

struct alignas(16) FogBlock {
  glm::vec4 scattering{0.0f};  // rgb σ_s, w: g
  glm::vec4 extinction{0.0f};  // rgb σ_t = σ_s + σ_a, w: max distance
  glm::ivec4 counts{0};        // x: steps, y: interleave n, z: gather radius
};
static_assert(sizeof(FogBlock) == 48, "std140 layout of FogParams");
inline constexpr unsigned kFogParamsBinding = 2;

[[nodiscard]] FogBlock fogBlock(const FogSettings& s);

}  // namespace cl
