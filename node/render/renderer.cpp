#include "node/render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/check.hpp"
#include "node/gl/check.hpp"
#include "node/gl/readback.hpp"
#include "node/render/channels.hpp"
#include "node/render/pass_timer.hpp"
#include "node/scene/camera.hpp"

namespace cl {

namespace {

// The camera's part of the constants.
void setCameraConstants(FrameConstants& c, const CameraSettings& camera, int width, int height) {
  const CameraMatrices cam = cameraMatrices(camera, width, height);
  c.view = cam.view;
  c.viewProjection = cam.projection * cam.view;
  c.inverseView = cam.inverseView;
  // z: the G-buffer's depth test compares view depth scaled by a power of two at most 1/far
  // (exact, so it orders fragments as the depth composite does: shaders/gbuffer.frag).
  const float depthScale = std::exp2(-std::ceil(std::log2(std::max(camera.farPlane, 1e-30f))));
  c.cameraParams = glm::vec4(cam.tanHalfFovY * cam.aspect, cam.tanHalfFovY, depthScale, 0.0f);
}

FrameConstants makeConstants(const Config& config, const Bounds& bounds) {
  FrameConstants c;
  setCameraConstants(c, config.camera, config.image.width, config.image.height);
  c.lightViewProjection = sunViewProjection(config.sun.direction, bounds);
  c.sunDirection = glm::vec4(config.sun.direction, 0.0f);
  c.sunIrradiance = glm::vec4(config.sun.irradiance, 0.0f);
  c.skyRadiance = glm::vec4(config.skyRadiance, 0.0f);
  // Shadow-map texel footprint in world units: the orthographic window spans the bounding sphere.
  const float span = 2.0f * std::max(bounds.radius(), 1e-3f) * 1.01f;
  const float texelWorld = span / static_cast<float>(config.sun.shadowMapSize);
  c.shadowParams = glm::vec4(2e-4f, 1.5f * texelWorld,
                             1.0f / static_cast<float>(config.sun.shadowMapSize), 0.0f);
  c.imageSize = glm::ivec4(config.image.width, config.image.height, config.sun.shadowMapSize,
                           config.sun.shadowMapSize);
  return c;
}

}  // namespace

namespace {

using channels::kFrameCount;

// One pixel of the frame's channels under the medium's radiance L and transmittance T.
void composePixel(float* out, const float* L, float T) {
  for (int c = 0; c < 3; ++c) out[channels::kColor.offset + c] = L[c] + T * out[c];
  out[3] = 1.0f - T * (1.0f - out[3]);
  for (int c = 0; c < 3; ++c) out[channels::kVolume.offset + c] = L[c];
  out[channels::kVolume.offset + 3] = T;
}

// GL's images are bottom-up: calls f(y, x, i) for every pixel of a width × height region, y
// counted from the top row, i the pixel's index in GL's row order.
template <class F>
void forEachPixelFromGl(int width, int height, F&& f) {
  for (int y = 0; y < height; ++y) {
    const std::size_t glRow = static_cast<std::size_t>(height - 1 - y) * width;
    for (int x = 0; x < width; ++x) f(y, x, glRow + x);
  }
}

// `group` of the frame's channels at `out` from pixel i of a plane of `stride` floats a pixel.
void copyPlane(float* out, channels::Group group, std::span<const float> plane, std::size_t i,
               int stride) {
  for (int c = 0; c < group.count; ++c) out[group.offset + c] = plane[stride * i + c];
}

// Depth as GL stores it (0 where nothing was drawn) and as the frame carries it (+inf there).
float frameDepth(float glDepth) {
  return glDepth > 0.0f ? glDepth : std::numeric_limits<float>::infinity();
}
float glDepthOf(float frameDepth) {
  return std::isinf(frameDepth) ? 0.0f : frameDepth;
}

// The bounding box of the pixels a read-back found drawn (what a rank's fragment holds: the
// compositor skips the rest).
class DrawnBounds {
 public:
  DrawnBounds(int width, int height) : x0_(width), y0_(height) {}
  void add(int x, int y) {
    x0_ = std::min(x0_, x), x1_ = std::max(x1_, x);
    y0_ = std::min(y0_, y), y1_ = std::max(y1_, y);
  }
  [[nodiscard]] Region region() const {
    return x1_ < 0 ? Region{} : Region{x0_, y0_, x1_ - x0_ + 1, y1_ - y0_ + 1};
  }

 private:
  int x0_, y0_, x1_ = -1, y1_ = -1;
};

// No medium: L = 0, T = 1 (the colour unchanged, the AOVs set).
constexpr float kNoMedium[3] = {0.0f, 0.0f, 0.0f};

// One pixel of the volume pass's sums (Σ L.rgb, Σ T) as the means (L, 1 − T) of volumeLayout().
void volumeMeans(const float* sums, float* out, float invSamples) {
  for (int c = 0; c < 3; ++c) out[c] = sums[c] * invSamples;
  out[3] = 1.0f - sums[3] * invSamples;
}

}  // namespace

void composeVolume(compositor::Image& region, const compositor::Fragment& volume, int firstRow,
                   int firstColumn) {
  CL_CHECK_EQ(region.channelCount(), kFrameCount);
  CL_CHECK(volume.layout() == volumeLayout());
  CL_CHECK_GE(firstColumn, 0);
  CL_CHECK_LE(firstColumn + region.width(), volume.width());
  CL_CHECK_LE(firstRow + region.height(), volume.height());
  for (int y = 0; y < region.height(); ++y) {
    const auto* px = reinterpret_cast<const float*>(volume.pixel(firstColumn, firstRow + y));
    float* out = region.row(y).data();
    for (int x = 0; x < region.width(); ++x, out += kFrameCount, px += 4)
      composePixel(out, px, 1.0f - px[3]);
  }
}

Renderer::Renderer(const Config& config, const Scene& scene, const Bounds& worldBounds,
                   const VolumeData* volume)
    : width_(config.image.width),
      height_(config.image.height),
      constants_(makeConstants(config, worldBounds)),
      constantsBuffer_(gl::Buffer::create()),
      scene_(scene),
      shadow_(config.sun.shadowMapSize),
      gbuffer_(config.image.width, config.image.height),
      ao_(config.ao, config.image.width, config.image.height),
      lighting_(config.ao, volume != nullptr),
      scatter_(config.fog, config.image.width, config.image.height) {
  glNamedBufferStorage(constantsBuffer_.id(), sizeof(FrameConstants), &constants_,
                       GL_DYNAMIC_STORAGE_BIT);
  if (volume) {
    volume_ = std::make_unique<VolumePass>(config.volume, *volume, config.sun.direction);
    volumeWhole_ = volume->whole;
    bindConstants();
    volume_->computeLightShare();
  }
  gl::checkGl("creating the renderer");
}

void Renderer::setCamera(const CameraSettings& camera) {
  setCameraConstants(constants_, camera, width_, height_);
  glNamedBufferSubData(constantsBuffer_.id(), 0, sizeof(FrameConstants), &constants_);
  gl::checkGl("updating the camera");
}

void Renderer::bindConstants() const {
  glBindBufferBase(GL_UNIFORM_BUFFER, kFrameConstantsBinding, constantsBuffer_.id());
}

int Renderer::halo() const {
  return std::max(ao_.settings().halo(height_), scatter_.settings().gatherRadius());
}

void Renderer::shade(const Region& glRegion, PassTimer* timer) {
  ao_.render({gbuffer_.viewDepth(), gbuffer_.normal(), gbuffer_.backDepth()}, glRegion);
  if (timer) timer->lap("ao");
  if (volume_) volume_->volume().bind();
  lighting_.render({gbuffer_.viewDepth(), gbuffer_.normal(), gbuffer_.albedo(),
                    shadow_.depthTexture(), ao_.obscurance(), volume_ ? volume_->lightTotal() : 0},
                   glRegion);
  if (timer) timer->lap("lighting");
  scatter_.render({gbuffer_.viewDepth(), shadow_.depthTexture(), lighting_.color()}, glRegion);
  if (timer) timer->lap("scatter");
}

RegionResult Renderer::render(const Region& region) {
  // One process: one chunk, the whole frame, each block at its own place in the compact image, so
  // the region's medium is the compact image's pixels under the region.
  const decomp::BlockInterleave whole(width_, height_, 1);
  bool drawn = false;
  RegionResult result =
      render(region, {whole, [&] { return std::exchange(drawn, true) ? -1 : 0; }});
  if (volume_ && !region.empty())
    composeVolume(result.image, result.volumeChunks.at(0), region.y, region.x);
  result.volumeChunkIds.clear();
  result.volumeChunks.clear();
  return result;
}

RegionResult Renderer::render(const Region& region, const VolumeDeal& deal) {
  const decomp::BlockInterleave& chunks = deal.chunks;
  CL_CHECK_EQ(chunks.width(), width_);
  CL_CHECK_EQ(chunks.height(), height_);
  RegionResult result;
  result.image = compositor::Image(region.width, region.height, frameChannels());
  if (region.empty() && !volume_) return result;
  const Region glRegion = toGl(region);
  bindConstants();

  PassTimer timer(result.passes, &passObserver_);
  shadow_.render(scene_);
  timer.lap("shadow");
  // The tile and its halo: the ambient pass reads the G-buffer around the tile. The medium's
  // blocks lie all over the frame, and each clips its rays at the surfaces: then the whole frame.
  const Region full{0, 0, width_, height_};
  const Region drawn = volume_ ? full : glRegion.grownWithin(halo(), width_, height_);
  gbuffer_.render(scene_, drawn);
  timer.lap("gbuffer");
  if (hasSecondLayer()) {
    gbuffer_.renderBackLayer(scene_, drawn);
    gbuffer_.renderNextLayer(scene_, drawn, gbuffer_.viewDepth());
    gbuffer_.renderNextBackLayer(scene_, drawn);
    timer.lap("gbuffer-back");
  }
  if (!region.empty()) shade(glRegion, &timer);
  if (volume_) {
    // Chunk by chunk, each read back as it is done (the (L, 1 − T) means of its blocks).
    const float invSamples = 1.0f / static_cast<float>(volume_->samples());
    for (int c = deal.next(); c >= 0; c = deal.next()) {
      CL_CHECK_LT(c, chunks.ranks());
      compositor::Fragment& blocks = result.volumeChunks.emplace_back(
          chunks.compactWidth(), chunks.compactHeight(c), volumeLayout());
      result.volumeChunkIds.push_back(c);
      if (chunks.count(c) == 0) continue;
      volume_->renderBlocks({gbuffer_.viewDepth(), shadow_.depthTexture()}, chunks, c, progress_);
      result.volume += volume_->counters();
      const gl::ReadRequest request{
          volume_->accumulated(), {0, 0, blocks.width(), blocks.height()}, 4};
      reader_.read(std::span(&request, 1), [&](std::span<const std::span<const float>> planes) {
        const std::span<const float> acc = planes[0];
        auto* px = reinterpret_cast<float*>(blocks.bytes().data());
        for (std::size_t i = 0; i < blocks.pixelCount(); ++i, px += 4)
          volumeMeans(&acc[4 * i], px, invSamples);
      });
    }
    timer.lap("volume", false);
  }
  if (region.empty()) {
    timer.finish();
    return result;
  }

  // One read-back of colour, AOVs and G-buffer together, interleaved into the frame's channels
  // straight from the mapped buffer (GL's rows are bottom-up). Brick mode
  // reads the G-buffer and the colour at different times (readGBuffer, readShaded); tiles need
  // both at once.
  const Region local{0, 0, region.width, region.height};
  const bool fog = scatter_.settings().enabled;
  const gl::ReadRequest requests[] = {
      {lighting_.color(), local, 4},    {gbuffer_.viewDepth(), glRegion, 1},
      {gbuffer_.normal(), glRegion, 4}, {gbuffer_.albedo(), glRegion, 4},
      {lighting_.aov(), local, 4},      {fog ? scatter_.scatter() : 0, local, 4}};
  compositor::Image& img = result.image;
  CL_CHECK_EQ(img.channelCount(), kFrameCount);
  // The scatter plane only with fog.
  reader_.read(std::span(requests, fog ? 6 : 5),
               [&](std::span<const std::span<const float>> planes) {
                 forEachPixelFromGl(region.width, region.height, [&](int y, int x, std::size_t i) {
                   float* out = img.row(y).data() + static_cast<std::size_t>(x) * kFrameCount;
                   copyPlane(out, channels::kColor, planes[0], i, 4);
                   out[channels::kDepth.offset] = frameDepth(planes[1][i]);
                   copyPlane(out, channels::kNormal, planes[2], i, 4);
                   copyPlane(out, channels::kAlbedo, planes[3], i, 4);
                   copyPlane(out, channels::kAmbient, planes[4], i, 4);
                   if (fog) copyPlane(out, channels::kScatter, planes[5], i, 4);
                   // A medium is composed once its pixels are redistributed (composeVolume).
                   if (!volume_) composePixel(out, kNoMedium, 1.0f);
                 });
               });
  timer.lap("readback", false);
  timer.finish();
  return result;
}

void Renderer::renderShadowMap() {
  bindConstants();
  shadow_.render(scene_);
}

compositor::Fragment Renderer::renderGBufferFragment() {
  bindConstants();
  const Region full{0, 0, width_, height_};
  gbuffer_.render(scene_, toGl(full));
  return readGBuffer(full);
}

compositor::Fragment Renderer::readBackLayer(int channel) {
  const Region full{0, 0, width_, height_};
  compositor::Fragment out(width_, height_, backLayerLayout(), fragmentMemory_);
  // Channel 0 alone as GL_RED; channel 1 needs GL_RG, channel 2 GL_RGBA.
  const int components = channel == 2 ? 4 : channel + 1;
  const gl::ReadRequest request{gbuffer_.backDepth(), toGl(full), components};
  DrawnBounds drawn(width_, height_);
  reader_.read(std::span(&request, 1), [&](std::span<const std::span<const float>> planes) {
    forEachPixelFromGl(width_, height_, [&](int y, int x, std::size_t i) {
      const float depth =
          planes[0][static_cast<std::size_t>(components) * i + static_cast<std::size_t>(channel)];
      *reinterpret_cast<float*>(out.pixel(x, y)) = frameDepth(depth);
      if (depth > 0.0f) drawn.add(x, y);
    });
  });
  out.setActiveBounds(drawn.region());
  return out;
}

compositor::Fragment Renderer::renderBackLayerFragment() {
  bindConstants();
  gbuffer_.renderBackLayer(scene_, toGl(Region{0, 0, width_, height_}));
  return readBackLayer(0);
}

compositor::Fragment Renderer::renderNextLayerFragment(std::span<const float> firstLayer) {
  bindConstants();
  uploadDepth(gbuffer_.viewDepth(), firstLayer);
  gbuffer_.renderNextLayer(scene_, toGl(Region{0, 0, width_, height_}), gbuffer_.viewDepth());
  return readBackLayer(1);
}

compositor::Fragment Renderer::renderNextBackLayerFragment(std::span<const float> nextLayer) {
  bindConstants();
  uploadDepth(gbuffer_.nextDepth(), nextLayer);
  gbuffer_.renderNextBackLayer(scene_, toGl(Region{0, 0, width_, height_}));
  return readBackLayer(2);
}

compositor::Fragment Renderer::readGBuffer(const Region& region) {
  compositor::Fragment out(region.width, region.height, gbufferLayout(), fragmentMemory_);
  const Region glRegion = toGl(region);
  const gl::ReadRequest requests[] = {{gbuffer_.viewDepth(), glRegion, 1},
                                      {gbuffer_.normal(), glRegion, 4},
                                      {gbuffer_.albedo(), glRegion, 4}};
  DrawnBounds drawn(region.width, region.height);
  reader_.read(requests, [&](std::span<const std::span<const float>> planes) {
    forEachPixelFromGl(region.width, region.height, [&](int y, int x, std::size_t i) {
      auto* px = reinterpret_cast<float*>(out.pixel(x, y));
      const float depth = planes[0][i];
      px[channels::kGbufferDepth.offset] = frameDepth(depth);  // nothing drawn: the identity
      copyPlane(px, channels::kGbufferNormal, planes[1], i, 4);
      copyPlane(px, channels::kGbufferAlbedo, planes[2], i, 4);
      if (depth > 0.0f) drawn.add(x, y);
    });
  });
  out.setActiveBounds(drawn.region());
  return out;
}

compositor::Image Renderer::readShaded(const Region& region, const compositor::Fragment& gbuffer,
                                       int firstRow) {
  compositor::Image img(region.width, region.height, frameChannels());
  CL_CHECK_EQ(img.channelCount(), kFrameCount);
  CL_CHECK_EQ(gbufferLayout().count(), channels::kGbufferCount);
  const Region local{0, 0, region.width, region.height};
  const bool fog = scatter_.settings().enabled;
  const gl::ReadRequest requests[] = {{lighting_.color(), local, 4},
                                      {lighting_.aov(), local, 4},
                                      {fog ? scatter_.scatter() : 0, local, 4}};
  reader_.read(std::span(requests, fog ? 3 : 2),
               [&](std::span<const std::span<const float>> planes) {
                 forEachPixelFromGl(region.width, region.height, [&](int y, int x, std::size_t i) {
                   const auto* px = reinterpret_cast<const float*>(gbuffer.pixel(x, firstRow + y));
                   float* out = img.row(y).data() + static_cast<std::size_t>(x) * kFrameCount;
                   copyPlane(out, channels::kColor, planes[0], i, 4);
                   // The G-buffer's channels are the frame's from Z on, in the same order.
                   for (int c = 0; c < channels::kGbufferCount; ++c)
                     out[channels::kDepth.offset + c] = px[c];
                   copyPlane(out, channels::kAmbient, planes[1], i, 4);
                   if (fog) copyPlane(out, channels::kScatter, planes[2], i, 4);
                   composePixel(out, kNoMedium, 1.0f);  // brick mode joins the volume later
                 });
               });
  return img;
}

compositor::Image Renderer::shadeRegion(const Region& region, const compositor::Fragment& gbuffer,
                                        const Region& gbufferRows, const SecondLayerRows& layers) {
  if (region.empty()) return compositor::Image(region.width, region.height, frameChannels());
  CL_CHECK_EQ(gbuffer.width(), gbufferRows.width);
  CL_CHECK_EQ(gbuffer.height(), gbufferRows.height);
  CL_CHECK_EQ(region.width, width_);
  CL_CHECK_EQ(gbufferRows.width, width_);
  CL_CHECK_LE(gbufferRows.y, region.y);
  CL_CHECK_GE(gbufferRows.y + gbufferRows.height, region.y + region.height);
  CL_CHECK(gbuffer.layout() == gbufferLayout());
  bindConstants();
  // The composited band and its halo back into the G-buffer textures, GL row order.
  const std::size_t n = gbufferRows.area();
  std::vector<float> depth(n), normal(4 * n), albedo(4 * n);
  forEachPixelFromGl(width_, gbufferRows.height, [&](int y, int x, std::size_t i) {
    const auto* px = reinterpret_cast<const float*>(gbuffer.pixel(x, y));
    const float z = px[channels::kGbufferDepth.offset];
    depth[i] = glDepthOf(z);
    for (int c = 0; c < 3; ++c) {
      normal[4 * i + c] = px[channels::kGbufferNormal.offset + c];
      albedo[4 * i + c] = px[channels::kGbufferAlbedo.offset + c];
    }
    normal[4 * i + 3] = 0.0f;
    albedo[4 * i + 3] = std::isinf(z) ? 0.0f : 1.0f;
  });
  const Region glRows = toGl(gbufferRows);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(gbuffer_.viewDepth(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RED, GL_FLOAT, depth.data());
  glTextureSubImage2D(gbuffer_.normal(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RGBA, GL_FLOAT, normal.data());
  glTextureSubImage2D(gbuffer_.albedo(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RGBA, GL_FLOAT, albedo.data());
  if (hasSecondLayer()) {
    // The layer's three composites (back faces, next surfaces, where the next solids end) as
    // the R, G and B of its texture.
    const compositor::Fragment* parts[] = {layers.back, layers.next, layers.nextBack};
    for (const compositor::Fragment* layer : parts) {
      CL_CHECK(layer != nullptr);
      CL_CHECK_EQ(layer->width(), gbufferRows.width);
      CL_CHECK_EQ(layer->height(), gbufferRows.height);
      CL_CHECK(layer->layout() == backLayerLayout());
    }
    std::vector<float> texels(4 * n, 0.0f);
    forEachPixelFromGl(width_, gbufferRows.height, [&](int y, int x, std::size_t i) {
      for (std::size_t c = 0; c < 3; ++c)
        texels[4 * i + c] = glDepthOf(*reinterpret_cast<const float*>(parts[c]->pixel(x, y)));
    });
    glTextureSubImage2D(gbuffer_.backDepth(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                        GL_RGBA, GL_FLOAT, texels.data());
  }
  gl::checkGl("uploading the composited G-buffer");
  shade(toGl(region));
  return readShaded(region, gbuffer, region.y - gbufferRows.y);
}

void Renderer::uploadDepth(GLuint texture, std::span<const float> viewDepth) {
  CL_CHECK_EQ(viewDepth.size(), static_cast<std::size_t>(width_) * height_);
  std::vector<float> depth(viewDepth.size());
  forEachPixelFromGl(width_, height_, [&](int y, int x, std::size_t i) {
    depth[i] = glDepthOf(viewDepth[static_cast<std::size_t>(y) * width_ + x]);
  });
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(texture, 0, 0, 0, width_, height_, GL_RED, GL_FLOAT, depth.data());
}

compositor::Fragment Renderer::renderVolumeFragment(std::span<const float> viewDepth,
                                                    VolumeCounters& counters) {
  CL_CHECK(volume_ != nullptr);
  bindConstants();
  uploadDepth(gbuffer_.viewDepth(), viewDepth);
  const Region full{0, 0, width_, height_};
  volume_->render({gbuffer_.viewDepth(), shadow_.depthTexture()}, full, progress_);
  counters = volume_->counters();
  compositor::Fragment out(width_, height_, volumeLayout(), fragmentMemory_);
  const float inv = 1.0f / static_cast<float>(volume_->samples());
  const gl::ReadRequest request{volume_->accumulated(), full, 4};
  reader_.read(std::span(&request, 1), [&](std::span<const std::span<const float>> planes) {
    forEachPixelFromGl(width_, height_, [&](int y, int x, std::size_t i) {
      volumeMeans(&planes[0][4 * i], reinterpret_cast<float*>(out.pixel(x, y)), inv);
    });
  });
  out.fitActiveBoundsToNonZero();
  return out;
}

void Renderer::prepareForwarding(const decomp::KdTree& tree, int rank) {
  CL_CHECK(volume_ != nullptr);
  if (!forward_)
    forward_ =
        std::make_unique<ForwardPass>(volume_->volume(), tree, rank, volumeWhole_, width_, height_);
}

void Renderer::beginForwarding(const decomp::KdTree& tree, int rank,
                               std::span<const float> viewDepth, bool records) {
  prepareForwarding(tree, rank);
  volume_->volume().clearCounters();
  forward_->clear(records);
  bindConstants();
  uploadDepth(gbuffer_.viewDepth(), viewDepth);
}

void Renderer::forwardCamera(int firstSample, int samples, int y0, int rows, PathsByRank& out) {
  bindConstants();
  forward_->traceCamera({gbuffer_.viewDepth(), shadow_.depthTexture()}, firstSample, samples, y0,
                        rows, out);
}

void Renderer::forwardIncoming(std::span<const ForwardedPath> paths, PathsByRank& out) {
  bindConstants();
  forward_->traceIncoming({gbuffer_.viewDepth(), shadow_.depthTexture()}, paths, out);
}

compositor::Fragment Renderer::forwardedFragment() const {
  compositor::Fragment out(width_, height_, volumeLayout(), fragmentMemory_);
  forward_->readDeposits(volume_->samples(), out);
  return out;
}

}  // namespace cl
