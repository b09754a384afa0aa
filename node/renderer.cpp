#include "node/renderer.hpp"

#include <chrono>
#include <limits>

#include "mpi/check.hpp"
#include "node/gl/egl_context.hpp"
#include "node/gl/readback.hpp"
#include "node/scene/camera.hpp"

namespace cl {

namespace {

class PassTimer {
 public:
  explicit PassTimer(std::vector<PassTime>& out) : out_(out) {}
  // Ends the running pass (after the GPU has finished it) and starts the next.
  void lap(const char* name) {
    glFinish();
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({name, std::chrono::duration<double, std::milli>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<PassTime>& out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

FrameConstants makeConstants(const Config& config, const Scene& scene) {
  const CameraMatrices cam = cameraMatrices(config.camera, config.image.width, config.image.height);
  FrameConstants c;
  c.view = cam.view;
  c.viewProjection = cam.projection * cam.view;
  c.inverseView = cam.inverseView;
  c.lightViewProjection = sunViewProjection(config.sun.direction, scene.bounds);
  c.sunDirection = glm::vec4(config.sun.direction, 0.0f);
  c.sunIrradiance = glm::vec4(config.sun.irradiance, 0.0f);
  c.skyRadiance = glm::vec4(config.skyRadiance, 0.0f);
  c.cameraParams = glm::vec4(cam.tanHalfFovY * cam.aspect, cam.tanHalfFovY, 0.0f, 0.0f);
  // Shadow-map texel footprint in world units: the orthographic window spans the bounding sphere.
  const float span = 2.0f * std::max(scene.bounds.radius(), 1e-3f) * 1.01f;
  const float texelWorld = span / static_cast<float>(config.sun.shadowMapSize);
  c.shadowParams = glm::vec4(2e-4f, 1.5f * texelWorld,
                             1.0f / static_cast<float>(config.sun.shadowMapSize), 0.0f);
  c.imageSize = glm::ivec4(config.image.width, config.image.height, config.sun.shadowMapSize,
                           config.sun.shadowMapSize);
  return c;
}

}  // namespace

const std::vector<std::string>& frameChannels() {
  static const std::vector<std::string> kChannels = {"R",        "G",        "B",        "A",
                                                     "Z",        "normal.X", "normal.Y", "normal.Z",
                                                     "albedo.R", "albedo.G", "albedo.B"};
  return kChannels;
}

Renderer::Renderer(const Config& config, const Scene& scene)
    : width_(config.image.width),
      height_(config.image.height),
      constants_(makeConstants(config, scene)),
      constantsBuffer_(gl::Buffer::create()),
      scene_(scene),
      shadow_(config.sun.shadowMapSize),
      gbuffer_(config.image.width, config.image.height) {
  glNamedBufferStorage(constantsBuffer_.id(), sizeof(FrameConstants), &constants_, 0);
  gl::checkGl("creating the renderer");
}

RegionResult Renderer::render(const Region& region) {
  RegionResult result;
  const int height = height_;
  result.image = compositor::Image(region.width, region.height, frameChannels());
  if (region.empty()) return result;
  const Region glRegion{region.x, height - region.y - region.height, region.width, region.height};
  glBindBufferBase(GL_UNIFORM_BUFFER, kFrameConstantsBinding, constantsBuffer_.id());

  PassTimer timer(result.passes);
  shadow_.render(scene_);
  timer.lap("shadow");
  gbuffer_.render(scene_, glRegion);
  timer.lap("gbuffer");
  lighting_.render(
      {gbuffer_.viewDepth(), gbuffer_.normal(), gbuffer_.albedo(), shadow_.depthTexture()},
      glRegion);
  timer.lap("lighting");

  const Region local{0, 0, region.width, region.height};
  const gl::ReadRequest requests[] = {{lighting_.color(), local, 4},
                                      {gbuffer_.viewDepth(), glRegion, 1},
                                      {gbuffer_.normal(), glRegion, 4},
                                      {gbuffer_.albedo(), glRegion, 4}};
  // Interleave into the frame's channels straight from the mapped buffer, flipping GL's
  // bottom-up rows.
  compositor::Image& img = result.image;
  CL_CHECK_EQ(img.channelCount(), 11);
  const float inf = std::numeric_limits<float>::infinity();
  reader_.read(requests, [&](std::span<const std::span<const float>> planes) {
    for (int y = 0; y < region.height; ++y) {
      const std::size_t glRow = static_cast<std::size_t>(region.height - 1 - y) * region.width;
      float* out = img.row(y).data();
      for (int x = 0; x < region.width; ++x, out += 11) {
        const std::size_t i = glRow + x;
        for (int c = 0; c < 4; ++c) out[c] = planes[0][4 * i + c];
        const float depth = planes[1][i];
        out[4] = depth > 0.0f ? depth : inf;  // +inf where nothing was hit
        for (int c = 0; c < 3; ++c) out[5 + c] = planes[2][4 * i + c];
        for (int c = 0; c < 3; ++c) out[8 + c] = planes[3][4 * i + c];
      }
    }
  });
  timer.lap("readback");
  return result;
}

}  // namespace cl
