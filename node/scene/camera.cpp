#include "node/scene/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace cl {

CameraMatrices cameraMatrices(const CameraSettings& camera, int width, int height) {
  CameraMatrices m;
  m.aspect = static_cast<float>(width) / static_cast<float>(height);
  const float fov = glm::radians(camera.fovYDegrees);
  m.tanHalfFovY = std::tan(0.5f * fov);
  m.view = glm::lookAt(camera.position, camera.lookAt, camera.up);
  m.inverseView = glm::inverse(m.view);
  m.projection = glm::perspective(fov, m.aspect, camera.nearPlane, camera.farPlane);
  return m;
}

}  // namespace cl
