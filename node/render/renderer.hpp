#pragma once
// One rank's renderer: the GL resources for a configured scene, and the passes that turn them into
// the rank's region of the frame (docs/design.md, "One frame").
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "compositor/fragment.hpp"
#include "compositor/image.hpp"
#include "core/region.hpp"
#include "decomp/block_interleave.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/readback.hpp"
#include "node/gpu/frame_constants.hpp"
#include "node/gpu/gpu_scene.hpp"
#include "node/passes/ao_pass.hpp"
#include "node/passes/forward_pass.hpp"
#include "node/passes/gbuffer_pass.hpp"
#include "node/passes/lighting_pass.hpp"
#include "node/passes/scatter_pass.hpp"
#include "node/passes/shadow_pass.hpp"
#include "node/passes/volume_pass.hpp"
#include "node/render/channels.hpp"
#include "node/scene/scene.hpp"
#include "node/settings/settings.hpp"

namespace cl {

class PassTimer;

struct PassTime {
  std::string name;
  double milliseconds = 0.0;
};

// Told of each pass as it ends (rank 0's progress display).
using PassObserver = std::function<void(const std::string& pass)>;

struct RegionResult {
  compositor::Image image;  // the region, rows from the top, channels of frameChannels()
  std::vector<PassTime> passes;
  VolumeCounters volume;  // the volume pass's work (zero without a volume)
  // The second render() with a medium: the chunks of it this rank traced (their numbers, in the
  // order drawn, and each chunk's compact image of volumeLayout()), and the image not yet
  // composed with it — renderFrame brings each pixel to its tile (redistribute) and composes it
  // there (composeVolume).
  std::vector<int> volumeChunkIds;
  std::vector<compositor::Fragment> volumeChunks;
};

// How a frame's medium is traced: the frame's blocks in chunks — chunk c is the blocks of
// `chunks`' rank c — drawn one at a time from `next` until it gives −1 (a fixed deal gives each
// rank its own chunk; mpi::WorkCounter lets ranks take chunks as they become free).
struct VolumeDeal {
  const decomp::BlockInterleave& chunks;
  std::function<int()> next;
};

// The medium in front of the surfaces of a region (frameChannels()): colour L + T·colour, alpha
// 1 − T·(1 − alpha), and the AOVs volume.R/G/B (L) and volume.T. `volume` in volumeLayout(),
// the region's pixels in it from row `firstRow` and column `firstColumn` on.
void composeVolume(compositor::Image& region, const compositor::Fragment& volume, int firstRow,
                   int firstColumn = 0);

// The second layer's three composites on the rows of a G-buffer band (Renderer::shadeRegion).
struct SecondLayerRows {
  const compositor::Fragment* back = nullptr;
  const compositor::Fragment* next = nullptr;
  const compositor::Fragment* nextBack = nullptr;
};

class Renderer {
 public:
  // Needs a current GL context. `scene` is the geometry this rank draws (all of it in tile mode,
  // its brick's in brick mode); `worldBounds` are the whole scene's, which fix the sun's shadow
  // projection identically on every rank. Throws InternalError on GL failures.
  // `volume`, if the config has one, is this rank's block of it (copied to the GPU).
  Renderer(const Config& config, const Scene& scene, const Bounds& worldBounds,
           const VolumeData* volume = nullptr);

  // The next frames' camera (a sequence); the scene, the sun and the volume stay.
  void setCamera(const CameraSettings& camera);

  // Tile mode: every pass on `region` (image coordinates, origin top-left), and the medium on the
  // chunks `deal` gives this rank (the whole frame's blocks shared by the ranks, so that wherever
  // the medium lies every rank traces a share). The first form, for one process, composes the
  // medium itself.
  [[nodiscard]] RegionResult render(const Region& region);
  [[nodiscard]] RegionResult render(const Region& region, const VolumeDeal& deal);

  // Brick mode, step by step (node/brick_frame.cpp strings them together):
  void renderShadowMap();
  [[nodiscard]] std::vector<float> readShadowMap() const { return shadow_.read(); }
  void uploadShadowMap(std::span<const float> depths) { shadow_.upload(depths); }
  // This rank's geometry over the whole frame, read back as a fragment of gbufferLayout().
  [[nodiscard]] compositor::Fragment renderGBufferFragment();
  // Whether the ambient pass reads a second depth layer (ao.second_layer, a method that uses it):
  // only then is it drawn and, in brick mode, composited.
  [[nodiscard]] bool hasSecondLayer() const { return ao_.settings().readsSecondLayer(); }
  // This rank's geometry's second depth layer over the whole frame (node/passes/gbuffer_pass.hpp),
  // its back faces, its next surfaces beyond `firstLayer` (the composited first layer's view
  // depth over the whole frame, rows from the top, +inf where nothing was hit) and the back faces
  // beyond `nextLayer` (the composited next surfaces, likewise), each as a fragment of
  // backLayerLayout() with its active bounds: each joined by the depth operator.
  [[nodiscard]] compositor::Fragment renderBackLayerFragment();
  [[nodiscard]] compositor::Fragment renderNextLayerFragment(std::span<const float> firstLayer);
  [[nodiscard]] compositor::Fragment renderNextBackLayerFragment(std::span<const float> nextLayer);
  // Lights `region` (full-width rows) from a composited G-buffer band that covers the rows
  // `gbufferRows` ⊇ region — the region plus halo() rows each side, clipped to the image, so the
  // ambient pass reads across the region's border — and returns the region in frameChannels().
  // With the second layer, `layers` holds its composites on the same rows.
  [[nodiscard]] compositor::Image shadeRegion(const Region& region,
                                              const compositor::Fragment& gbuffer,
                                              const Region& gbufferRows,
                                              const SecondLayerRows& layers = {});
  // Pixels of G-buffer a region needs around it for the screen-space passes.
  [[nodiscard]] int halo() const;

  // Brick mode's volume: this brick's share of the light map, the sum of all shares back, and
  // the brick's volume over the whole frame, clipped at the composited depth `viewDepth` (the
  // whole frame's, rows from the top, +inf where nothing was hit), as a fragment of
  // volumeLayout() with its active bounds.
  [[nodiscard]] bool hasVolume() const { return volume_ != nullptr; }
  [[nodiscard]] std::vector<float> volumeLightShare() const { return volume_->readLightShare(); }
  void setVolumeLightTotal(std::span<const float> total) { volume_->setLightTotal(total); }
  [[nodiscard]] bool hasVolumeLightTotal() const { return volume_->hasLightTotal(); }
  [[nodiscard]] compositor::Fragment renderVolumeFragment(std::span<const float> viewDepth,
                                                          VolumeCounters& counters);
  // Brick mode's multiple scattering by path forwarding (node/frame/forward_rounds.hpp drives
  // the rounds): beginForwarding clips the camera rays at `viewDepth` (as renderVolumeFragment)
  // and clears the accumulation — the pass is made by prepareForwarding (its programs and
  // buffers, once for all frames: the job's set-up calls it) or else on the first call;
  // forwardCamera (rows of pixels, at most forwardCameraRows) and forwardIncoming trace a job;
  // forwardedFragment reads the accumulation.
  void prepareForwarding(const decomp::KdTree& tree, int rank);
  void beginForwarding(const decomp::KdTree& tree, int rank, std::span<const float> viewDepth,
                       bool records = false);
  // With records: the deposit records of the jobs since the last call.
  [[nodiscard]] std::vector<DepositRecord> takeForwardRecords() { return forward_->takeRecords(); }
  [[nodiscard]] int forwardCameraRows(int samples) const { return forward_->cameraRows(samples); }
  void forwardCamera(int firstSample, int samples, int y0, int rows, PathsByRank& out);
  void forwardIncoming(std::span<const ForwardedPath> paths, PathsByRank& out);
  [[nodiscard]] compositor::Fragment forwardedFragment() const;
  [[nodiscard]] const ForwardCounters& forwardCounters() const { return forward_->counters(); }
  [[nodiscard]] int volumeSamples() const { return volume_->samples(); }
  [[nodiscard]] VolumeCounters volumeCounters() const { return volume_->counters(); }
  // The volume's random streams' seed (volume.seed) for the next frames.
  void setVolumeSeed(int seed) { volume_->setSeed(seed); }
  [[nodiscard]] int frameWidth() const { return width_; }
  [[nodiscard]] int frameHeight() const { return height_; }
  // Where brick mode's fragments (G-buffer, volume) are placed: the node's shared memory, so
  // that partners on the node composite them in place (nullptr: the heap).
  void setFragmentMemory(compositor::BufferSource* memory) { fragmentMemory_ = memory; }
  // Reports the passes and the volume's samples as they are done (rank 0 only sets these).
  void setProgress(PassObserver passes, VolumeProgress volume) {
    passObserver_ = std::move(passes), progress_ = std::move(volume);
  }
  [[nodiscard]] const PassObserver& passObserver() const { return passObserver_; }
  [[nodiscard]] const VolumeProgress& volumeProgress() const { return progress_; }

 private:
  [[nodiscard]] Region toGl(const Region& region) const {
    return {region.x, height_ - region.y - region.height, region.width, region.height};
  }
  void bindConstants() const;
  // A whole frame's composited view depth (rows from the top, +inf: no surface) into `texture`
  // (R32F, 0: none): the G-buffer's depth, where the volume's camera rays are clipped and beyond
  // which the next surfaces lie, or the next surfaces, beyond which their solids end.
  void uploadDepth(GLuint texture, std::span<const float> viewDepth);
  // Channel 0 (back faces), 1 (next surfaces) or 2 (where the next solids end) of the second
  // layer's texture over the whole frame as a fragment of backLayerLayout(), with its active
  // bounds.
  [[nodiscard]] compositor::Fragment readBackLayer(int channel);
  // `region` of the G-buffer textures as a fragment of gbufferLayout(), with its active bounds
  // (in the fragment memory, if set).
  [[nodiscard]] compositor::Fragment readGBuffer(const Region& region);
  // The lighting pass's output for `region` beside `gbuffer`'s channels (its rows from
  // `firstRow` on), in frameChannels().
  [[nodiscard]] compositor::Image readShaded(const Region& region,
                                             const compositor::Fragment& gbuffer, int firstRow);
  // Ambient pass, lighting and light shafts on `glRegion`, the G-buffer being in place; with a
  // timer, a lap per pass.
  void shade(const Region& glRegion, PassTimer* timer = nullptr);

  int width_, height_;
  FrameConstants constants_;
  gl::Buffer constantsBuffer_;
  GpuScene scene_;
  ShadowPass shadow_;
  GBufferPass gbuffer_;
  AoPass ao_;
  LightingPass lighting_;
  ScatterPass scatter_;
  std::unique_ptr<VolumePass> volume_;
  std::unique_ptr<ForwardPass> forward_;
  Bounds volumeWhole_;
  VolumeProgress progress_;
  PassObserver passObserver_;
  gl::PixelReader reader_;
  compositor::BufferSource* fragmentMemory_ = nullptr;
};

}  // namespace cl
