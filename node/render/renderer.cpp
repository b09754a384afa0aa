#include "node/render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/check.hpp"
#include "node/gl/check.hpp"
#include "node/gl/readback.hpp"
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
  c.cameraParams = glm::vec4(cam.tanHalfFovY * cam.aspect, cam.tanHalfFovY, 0.0f, 0.0f);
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

const std::vector<std::string>& frameChannels() {
  static const std::vector<std::string> kChannels = {
      "R",          "G",          "B",          "A",         "Z",         "normal.X",
      "normal.Y",   "normal.Z",   "albedo.R",   "albedo.G",  "albedo.B",  "ao",
      "transfer.R", "transfer.G", "transfer.B", "scatter.R", "scatter.G", "scatter.B",
      "volume.R",   "volume.G",   "volume.B",   "volume.T"};
  return kChannels;
}

const compositor::PixelLayout& volumeLayout() {
  static const compositor::PixelLayout kLayout =
      compositor::PixelLayout::floats({"R", "G", "B", "A"});
  return kLayout;
}

namespace {

constexpr int kChannels = 22;
constexpr int kVolumeChannel = 18;

// One pixel of the frame's channels under the medium's radiance L and transmittance T.
void composePixel(float* out, const float* L, float T) {
  for (int c = 0; c < 3; ++c) out[c] = L[c] + T * out[c];
  out[3] = 1.0f - T * (1.0f - out[3]);
  for (int c = 0; c < 3; ++c) out[kVolumeChannel + c] = L[c];
  out[kVolumeChannel + 3] = T;
}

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
  CL_CHECK_EQ(region.channelCount(), kChannels);
  CL_CHECK(volume.layout() == volumeLayout());
  CL_CHECK_GE(firstColumn, 0);
  CL_CHECK_LE(firstColumn + region.width(), volume.width());
  CL_CHECK_LE(firstRow + region.height(), volume.height());
  for (int y = 0; y < region.height(); ++y) {
    const auto* px = reinterpret_cast<const float*>(volume.pixel(firstColumn, firstRow + y));
    float* out = region.row(y).data();
    for (int x = 0; x < region.width(); ++x, out += kChannels, px += 4)
      composePixel(out, px, 1.0f - px[3]);
  }
}

const compositor::PixelLayout& gbufferLayout() {
  static const compositor::PixelLayout kLayout = compositor::PixelLayout::floats(
      {"Z", "normal.X", "normal.Y", "normal.Z", "albedo.R", "albedo.G", "albedo.B"});
  return kLayout;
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
  ao_.render({gbuffer_.viewDepth(), gbuffer_.normal()}, glRegion);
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
  gbuffer_.render(scene_, volume_ ? full : glRegion.grownWithin(halo(), width_, height_));
  timer.lap("gbuffer");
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
    timer.lap("volume");
  }
  if (region.empty()) return result;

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
  CL_CHECK_EQ(img.channelCount(), kChannels);
  const float inf = std::numeric_limits<float>::infinity();
  // The scatter plane only with fog.
  reader_.read(
      std::span(requests, fog ? 6 : 5), [&](std::span<const std::span<const float>> planes) {
        for (int y = 0; y < region.height; ++y) {
          const std::size_t glRow = static_cast<std::size_t>(region.height - 1 - y) * region.width;
          float* out = img.row(y).data();
          for (int x = 0; x < region.width; ++x, out += kChannels) {
            const std::size_t i = glRow + x;
            for (int c = 0; c < 4; ++c) out[c] = planes[0][4 * i + c];
            const float depth = planes[1][i];
            out[4] = depth > 0.0f ? depth : inf;  // +inf where nothing was hit
            for (int c = 0; c < 3; ++c) out[5 + c] = planes[2][4 * i + c];
            for (int c = 0; c < 3; ++c) out[8 + c] = planes[3][4 * i + c];
            for (int c = 0; c < 4; ++c) out[11 + c] = planes[4][4 * i + c];
            for (int c = 0; c < 3; ++c) out[15 + c] = fog ? planes[5][4 * i + c] : 0.0f;
            // A medium is composed once its pixels are redistributed (composeVolume).
            if (!volume_) composePixel(out, kNoMedium, 1.0f);
          }
        }
      });
  timer.lap("readback");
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

compositor::Fragment Renderer::readGBuffer(const Region& region) {
  compositor::Fragment out(region.width, region.height, gbufferLayout(), fragmentMemory_);
  const Region glRegion = toGl(region);
  const gl::ReadRequest requests[] = {{gbuffer_.viewDepth(), glRegion, 1},
                                      {gbuffer_.normal(), glRegion, 4},
                                      {gbuffer_.albedo(), glRegion, 4}};
  const float inf = std::numeric_limits<float>::infinity();
  int x0 = region.width, y0 = region.height, x1 = -1, y1 = -1;
  // Straight from the mapped buffer, flipping GL's bottom-up rows.
  reader_.read(requests, [&](std::span<const std::span<const float>> planes) {
    for (int y = 0; y < region.height; ++y) {
      const std::size_t glRow = static_cast<std::size_t>(region.height - 1 - y) * region.width;
      auto* px = reinterpret_cast<float*>(out.pixel(0, y));
      for (int x = 0; x < region.width; ++x, px += 7) {
        const std::size_t i = glRow + x;
        const float depth = planes[0][i];
        px[0] = depth > 0.0f ? depth : inf;  // nothing drawn: the identity (Z = inf, zeros)
        for (int c = 0; c < 3; ++c) px[1 + c] = planes[1][4 * i + c];
        for (int c = 0; c < 3; ++c) px[4 + c] = planes[2][4 * i + c];
        if (depth > 0.0f) {
          x0 = std::min(x0, x), x1 = std::max(x1, x);
          y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
      }
    }
  });
  // What this rank drew: the compositor skips the rest.
  out.setActiveBounds(x1 < 0 ? Region{} : Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
  return out;
}

compositor::Image Renderer::readShaded(const Region& region, const compositor::Fragment& gbuffer,
                                       int firstRow) {
  compositor::Image img(region.width, region.height, frameChannels());
  CL_CHECK_EQ(img.channelCount(), kChannels);
  CL_CHECK_EQ(gbufferLayout().count(), 7);
  const Region local{0, 0, region.width, region.height};
  const bool fog = scatter_.settings().enabled;
  const gl::ReadRequest requests[] = {{lighting_.color(), local, 4},
                                      {lighting_.aov(), local, 4},
                                      {fog ? scatter_.scatter() : 0, local, 4}};
  reader_.read(
      std::span(requests, fog ? 3 : 2), [&](std::span<const std::span<const float>> planes) {
        for (int y = 0; y < region.height; ++y) {
          const std::size_t glRow = static_cast<std::size_t>(region.height - 1 - y) * region.width;
          const auto* px = reinterpret_cast<const float*>(gbuffer.pixel(0, firstRow + y));
          float* out = img.row(y).data();
          for (int x = 0; x < region.width; ++x, out += kChannels, px += 7) {
            for (int c = 0; c < 4; ++c) out[c] = planes[0][4 * (glRow + x) + c];
            for (int c = 0; c < 7; ++c) out[4 + c] = px[c];
            for (int c = 0; c < 4; ++c) out[11 + c] = planes[1][4 * (glRow + x) + c];
            for (int c = 0; c < 3; ++c) out[15 + c] = fog ? planes[2][4 * (glRow + x) + c] : 0.0f;
            composePixel(out, kNoMedium, 1.0f);  // brick mode joins the volume later
          }
        }
      });
  return img;
}

compositor::Image Renderer::shadeRegion(const Region& region, const compositor::Fragment& gbuffer,
                                        const Region& gbufferRows) {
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
  for (int y = 0; y < gbufferRows.height; ++y) {
    const auto* px = reinterpret_cast<const float*>(gbuffer.pixel(0, y));
    const std::size_t glRow = static_cast<std::size_t>(gbufferRows.height - 1 - y) * width_;
    for (int x = 0; x < width_; ++x, px += 7) {
      const std::size_t i = glRow + x;
      depth[i] = std::isinf(px[0]) ? 0.0f : px[0];
      for (int c = 0; c < 3; ++c) normal[4 * i + c] = px[1 + c], albedo[4 * i + c] = px[4 + c];
      normal[4 * i + 3] = 0.0f;
      albedo[4 * i + 3] = std::isinf(px[0]) ? 0.0f : 1.0f;
    }
  }
  const Region glRows = toGl(gbufferRows);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(gbuffer_.viewDepth(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RED, GL_FLOAT, depth.data());
  glTextureSubImage2D(gbuffer_.normal(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RGBA, GL_FLOAT, normal.data());
  glTextureSubImage2D(gbuffer_.albedo(), 0, glRows.x, glRows.y, glRows.width, glRows.height,
                      GL_RGBA, GL_FLOAT, albedo.data());
  gl::checkGl("uploading the composited G-buffer");
  shade(toGl(region));
  return readShaded(region, gbuffer, region.y - gbufferRows.y);
}

compositor::Fragment Renderer::renderVolumeFragment(std::span<const float> viewDepth,
                                                    VolumeCounters& counters) {
  CL_CHECK(volume_ != nullptr);
  CL_CHECK_EQ(viewDepth.size(), static_cast<std::size_t>(width_) * height_);
  bindConstants();
  // The composited depth of the whole frame into the G-buffer's depth texture (GL rows).
  std::vector<float> depth(viewDepth.size());
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const float d = viewDepth[static_cast<std::size_t>(y) * width_ + x];
      depth[static_cast<std::size_t>(height_ - 1 - y) * width_ + x] = std::isinf(d) ? 0.0f : d;
    }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(gbuffer_.viewDepth(), 0, 0, 0, width_, height_, GL_RED, GL_FLOAT,
                      depth.data());
  const Region full{0, 0, width_, height_};
  volume_->render({gbuffer_.viewDepth(), shadow_.depthTexture()}, full, progress_);
  counters = volume_->counters();
  compositor::Fragment out(width_, height_, volumeLayout(), fragmentMemory_);
  const float inv = 1.0f / static_cast<float>(volume_->samples());
  int x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  const gl::ReadRequest request{volume_->accumulated(), full, 4};
  reader_.read(std::span(&request, 1), [&](std::span<const std::span<const float>> planes) {
    for (int y = 0; y < height_; ++y) {
      const std::size_t glRow = static_cast<std::size_t>(height_ - 1 - y) * width_;
      auto* px = reinterpret_cast<float*>(out.pixel(0, y));
      for (int x = 0; x < width_; ++x, px += 4) {
        volumeMeans(&planes[0][4 * (glRow + x)], px, inv);
        if (px[0] != 0.0f || px[1] != 0.0f || px[2] != 0.0f || px[3] != 0.0f) {
          x0 = std::min(x0, x), x1 = std::max(x1, x);
          y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
      }
    }
  });
  out.setActiveBounds(x1 < 0 ? Region{} : Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
  return out;
}

}  // namespace cl
