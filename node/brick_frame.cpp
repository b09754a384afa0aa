#include "node/brick_frame.hpp"

#include <chrono>

#include <epoxy/gl.h>

#include "compositor/gather.hpp"

namespace cl {

namespace {

class Laps {
 public:
  explicit Laps(std::vector<PassTime>& out) : out_(out) {}
  void lap(const char* name, bool gpu = false) {
    if (gpu) glFinish();
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({name, std::chrono::duration<double, std::milli>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<PassTime>& out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

FrameResult renderBrickFrame(const mpi::Communicator& comm, Renderer& renderer,
                             const Config& config, int root) {
  const std::uint64_t sentBefore = comm.bytesSent();
  FrameResult out;
  Laps laps(out.passes);

  // 1. Shadow map of this brick, then the minimum over all bricks: the map of the whole scene.
  renderer.renderShadowMap();
  laps.lap("shadow", true);
  std::vector<float> depths = renderer.readShadowMap();
  comm.allreduce(std::span<float>(depths), mpi::ReduceOp::kMin);
  renderer.uploadShadowMap(depths);
  laps.lap("shadow-min", true);

  // 2. G-buffer of this brick over the whole frame, 3. depth-composited into owned bands.
  const compositor::Fragment gbuffer = renderer.renderGBufferFragment();
  laps.lap("gbuffer", true);
  const compositor::Composited band = compositor::composite(
      comm, gbuffer, compositor::Operator::kDepthNearest, {}, config.compositor);
  laps.lap("composite");
  out.compositePlan = band.stats.plan;
  out.compositeBytes = band.stats.bytesSent;

  // 4. Lighting on the owned band.
  out.region = band.owned;
  const compositor::Image shaded = renderer.shadeRegion(band.owned, band.pixels);
  laps.lap("lighting", true);

  // 8. Gather ("wait" is load imbalance, "gather" the transfer).
  comm.barrier();
  laps.lap("wait");
  out.image = compositor::gatherRegions(comm, shaded, band.owned, config.image.width,
                                        config.image.height, root);
  laps.lap("gather");
  out.bytesSent = comm.bytesSent() - sentBefore;
  return out;
}

}  // namespace cl
