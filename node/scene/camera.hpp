#pragma once
// The pinhole camera of the config as matrices for a width × height image.
#include <glm/mat4x4.hpp>

#include "node/settings/settings.hpp"

namespace cl {

struct CameraMatrices {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::mat4 inverseView{1.0f};
  float tanHalfFovY = 1.0f;
  float aspect = 1.0f;
};

[[nodiscard]] CameraMatrices cameraMatrices(const CameraSettings& camera, int width, int height);

}  // namespace cl
