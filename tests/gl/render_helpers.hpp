#pragma once
// Renders a config (TOML text) on this process's context and the pixel rays of its camera.
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "compositor/image.hpp"
#include "node/config/config.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/camera.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume_data.hpp"

namespace cl::testing {

// One rank, tile mode, the whole image (with the config's volume, if any).
inline RegionResult renderConfigResult(const Config& config) {
  Scene scene = buildScene(config);
  const std::optional<VolumeData> volume = wholeVolume(config.volume, scene);
  Renderer renderer(config, scene, scene.bounds, volume ? &*volume : nullptr);
  return renderer.render({0, 0, config.image.width, config.image.height});
}

inline compositor::Image renderConfig(const Config& config) {
  return renderConfigResult(config).image;
}

// World-space direction through the centre of pixel (x, y) (origin top-left), scaled so that its
// view-space z is -1: the point at parameter t has view depth t.
inline glm::dvec3 pixelRay(const Config& config, int x, int y) {
  const CameraMatrices cam = cameraMatrices(config.camera, config.image.width, config.image.height);
  const int w = config.image.width, h = config.image.height;
  const double nx = (x + 0.5) / w * 2.0 - 1.0;
  const double ny = ((h - 1 - y) + 0.5) / h * 2.0 - 1.0;
  const glm::dvec3 view(nx * cam.tanHalfFovY * cam.aspect, ny * cam.tanHalfFovY, -1.0);
  return glm::dmat3(glm::mat3(cam.inverseView)) * view;
}

}  // namespace cl::testing
