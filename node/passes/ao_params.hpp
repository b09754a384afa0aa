#pragma once
// Parameters of the screen-space ambient pass (thesis 2.1, 2.2, 2.3 and the GTAO peer), in one
// place: the config's [ao] table fills AoSettings (node/settings/ao_settings.hpp), and AoBlock
// mirrors shaders/common/ao_params.glsl (std140, binding 1).
#include <glm/vec4.hpp>

#include "node/settings/ao_settings.hpp"

namespace cl {

// std140 mirror of AoParams in shaders/common/ao_params.glsl.
struct alignas(16) AoBlock {
  glm::vec4 shape{0.0f};  // x: R, y: p, z: bias (world units), w: max screen radius (pixels)
  glm::ivec4 counts{0};   // x: N, y: interleave n, z: blur radius, w: method
  glm::ivec4 layers{0};   // x: 1 with the second depth layer, y: steps per direction
};
static_assert(sizeof(AoBlock) == 48, "std140 layout of AoParams");
inline constexpr unsigned kAoParamsBinding = 1;

[[nodiscard]] AoBlock aoBlock(const AoSettings& s, int imageHeight);

// GTAO's split of N depth fetches into S slices of T steps each way (shaders/ao/ao.comp).
struct GtaoSplit {
  int slices, steps;
};
[[nodiscard]] GtaoSplit gtaoSplit(int samples);

// Texel fetches per pixel, as the shaders' loops make them: the centre's depth and normal, a depth
// and a normal per sample (GTAO: 2·S·T samples; samples that project off the image or beyond the
// reach are not fetched, nor the march's tests after a blocked one, so this is an upper bound),
// and the blur's depth, normal and raw obscurance per tap.
[[nodiscard]] int aoFetchesPerPixel(const AoSettings& s);

}  // namespace cl
