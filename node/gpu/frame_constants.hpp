#pragma once
// Per-frame constants, mirrored by shaders/common/frame.glsl (std140: only mat4, vec4, ivec4).
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace cl {

struct alignas(16) FrameConstants {
  glm::mat4 viewProjection{1.0f};
  glm::mat4 view{1.0f};
  glm::mat4 inverseView{1.0f};
  glm::mat4 lightViewProjection{1.0f};
  glm::vec4 sunDirection{0.0f};
  glm::vec4 sunIrradiance{0.0f};
  glm::vec4 skyRadiance{0.0f};
  glm::vec4 cameraParams{0.0f};
  glm::vec4 shadowParams{0.0f};
  glm::ivec4 imageSize{0};
};
static_assert(sizeof(FrameConstants) == 4 * 64 + 6 * 16, "std140 layout of FrameBlock");

inline constexpr unsigned kFrameConstantsBinding = 0;

}  // namespace cl
