#pragma once
// One rank's renderer: the GL resources for a configured scene, and the passes that turn them into
// the rank's region of the frame (DESIGN.md, "One frame").
#include <memory>
#include <string>
#include <vector>

#include "compositor/image.hpp"
#include "mpi/region.hpp"
#include "node/frame_constants.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/readback.hpp"
#include "node/gpu_scene.hpp"
#include "node/passes/gbuffer_pass.hpp"
#include "node/passes/lighting_pass.hpp"
#include "node/passes/shadow_pass.hpp"
#include "node/scene/config.hpp"
#include "node/scene/scene.hpp"

namespace cl {

struct PassTime {
  std::string name;
  double milliseconds = 0.0;
};

struct RegionResult {
  compositor::Image image;  // the region, rows from the top, channels of frameChannels()
  std::vector<PassTime> passes;
};

// The channels of a rendered frame, as they go into the EXR (documented in configs/README.md).
[[nodiscard]] const std::vector<std::string>& frameChannels();

class Renderer {
 public:
  // Needs a current GL context. Throws InternalError on GL failures.
  Renderer(const Config& config, const Scene& scene);
  // Renders `region` (image coordinates, origin top-left) of the configured image.
  [[nodiscard]] RegionResult render(const Region& region);

 private:
  int width_, height_;
  FrameConstants constants_;
  gl::Buffer constantsBuffer_;
  GpuScene scene_;
  ShadowPass shadow_;
  GBufferPass gbuffer_;
  LightingPass lighting_;
  gl::PixelReader reader_;
};

}  // namespace cl
