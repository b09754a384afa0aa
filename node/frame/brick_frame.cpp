#include "node/frame/brick_frame.hpp"

#include <limits>

#include "compositor/gather.hpp"
#include "compositor/halo.hpp"
#include "node/frame/forward_rounds.hpp"
#include "node/frame/log_average.hpp"
#include "node/render/channels.hpp"
#include "node/render/pass_timer.hpp"

namespace cl {

namespace {

// Collective: one float channel (at `offset` in a pixel) of a composite's bands over the whole
// frame on every rank, rows from the top (the bands are disjoint, +inf elsewhere: a minimum
// joins them).
std::vector<float> wholeFrame(const mpi::Communicator& comm, const compositor::Composited& part,
                              std::size_t offset, int width, int height) {
  std::vector<float> out(static_cast<std::size_t>(width) * height,
                         std::numeric_limits<float>::infinity());
  for (int y = 0; y < part.owned.height; ++y)
    for (int x = 0; x < width; ++x)
      out[static_cast<std::size_t>(part.owned.y + y) * width + x] =
          reinterpret_cast<const float*>(part.pixels.pixel(x, y))[offset];
  comm.allreduce(std::span<float>(out), mpi::ReduceOp::kMin);
  return out;
}

}  // namespace

FrameResult renderBrickFrame(const mpi::Communicator& comm, Renderer& renderer,
                             const Config& config, const decomp::KdTree& tree, int root,
                             const ForwardProgress& forwardProgress) {
  const std::uint64_t sentBefore = comm.bytesSent();
  FrameResult out;
  PassTimer laps(out.passes, &renderer.passObserver());

  // 1. Shadow map of this brick, then the minimum over all bricks: the map of the whole scene.
  renderer.renderShadowMap();
  laps.lap("shadow", true);
  std::vector<float> depths = renderer.readShadowMap();
  comm.allreduce(std::span<float>(depths), mpi::ReduceOp::kMin);
  renderer.uploadShadowMap(depths);
  laps.lap("shadow-min", false);
  if (renderer.hasVolume() && !renderer.hasVolumeLightTotal()) {
    // Optical depth is additive and the bricks partition space: the sum of the shares is the
    // whole volume's light map. The sun and the volume stay, so a sequence sums them once.
    std::vector<float> light = renderer.volumeLightShare();
    comm.allreduce(std::span<float>(light), mpi::ReduceOp::kSum);
    renderer.setVolumeLightTotal(light);
    laps.lap("volume-light", false);
  }

  // 2. G-buffer of this brick over the whole frame, 3. depth-composited into owned bands.
  compositor::Fragment gbuffer = renderer.renderGBufferFragment();
  laps.lap("gbuffer", false);
  const compositor::Composited band = compositor::composite(
      comm, std::move(gbuffer), compositor::Operator::kDepthNearest, {}, config.compositor);
  laps.lap("composite", false);
  out.compositePlan = band.stats.plan;
  out.compositeBytes = band.stats.bytesSent;
  out.compositeBytesReadInPlace = band.stats.bytesReadInPlace;

  // The rows around the band that the screen-space passes read, from the ranks that own them.
  const compositor::BandWithHalo withHalo =
      compositor::exchangeHalo(comm, band, config.image.height, renderer.halo());
  laps.lap("halo", false);
  // The composited depth over the whole frame, on every rank (the bands are disjoint, +inf
  // elsewhere: a minimum joins them): where the second layer's next surfaces lie beyond, and
  // where the volume's camera rays end.
  std::vector<float> depth;
  if (renderer.hasSecondLayer() || renderer.hasVolume()) {
    depth = wholeFrame(comm, band, channels::kGbufferDepth.offset, config.image.width,
                       config.image.height);
    laps.lap("frame-depth", false);
  }

  // The ambient pass's second depth layer — its back faces, its next surfaces, and where the
  // solids those begin end (drawn beyond the whole frame's next surfaces) — each its own
  // composite by the depth operator (each pixel's minimum: the one-rank layer), and the same
  // rows as the G-buffer's from their owners.
  compositor::BandWithHalo backRows, nextRows, nextBackRows;
  if (renderer.hasSecondLayer()) {
    const compositor::Composited back =
        compositor::composite(comm, renderer.renderBackLayerFragment(),
                              compositor::Operator::kDepthNearest, {}, config.compositor);
    backRows = compositor::fetchRows(comm, back, withHalo.rows);
    const compositor::Composited next =
        compositor::composite(comm, renderer.renderNextLayerFragment(depth),
                              compositor::Operator::kDepthNearest, {}, config.compositor);
    nextRows = compositor::fetchRows(comm, next, withHalo.rows);
    const compositor::Composited nextBack =
        compositor::composite(comm,
                              renderer.renderNextBackLayerFragment(wholeFrame(
                                  comm, next, 0, config.image.width, config.image.height)),
                              compositor::Operator::kDepthNearest, {}, config.compositor);
    nextBackRows = compositor::fetchRows(comm, nextBack, withHalo.rows);
    for (const compositor::Composited* c : {&back, &next, &nextBack}) {
      out.compositeBytes += c->stats.bytesSent;
      out.compositeBytesReadInPlace += c->stats.bytesReadInPlace;
    }
    laps.lap("gbuffer-back", false);
  }

  // 4. Ambient occlusion and lighting on the owned band.
  out.region = band.owned;
  SecondLayerRows layers;
  if (renderer.hasSecondLayer())
    layers = {&backRows.pixels, &nextRows.pixels, &nextBackRows.pixels};
  compositor::Image shaded =
      renderer.shadeRegion(band.owned, withHalo.pixels, withHalo.rows, layers);
  laps.lap("shading", false);

  // 5. The volume, clipped at the composited depth: multiple scattering by forwarding, each
  // rank launching the camera rays that enter the volume in its brick; or each brick's single
  // scattering over the whole frame.
  if (renderer.hasVolume()) {
    compositor::Composited joined;
    bool joinedHere = false;  // owner mode: the band's sums are this rank's already
    if (config.volume.brickScattering == BrickScattering::kForward) {
      // Multiple scattering: paths forwarded between the bricks; each rank's deposits summed.
      if (config.volume.brickDeposits == BrickDeposits::kOwner) {
        // Each deposit to the rank whose band holds its pixel: the bands' rows from every rank.
        std::vector<std::int32_t> bands(2 * static_cast<std::size_t>(comm.size()), 0);
        bands[2 * comm.rank()] = band.owned.y;
        bands[2 * comm.rank() + 1] = band.owned.height;
        comm.allreduce(std::span<std::int32_t>(bands), mpi::ReduceOp::kSum);
        DepositOwners owners{std::vector<int>(static_cast<std::size_t>(config.image.height), 0),
                             band.owned};
        for (int r = 0; r < comm.size(); ++r)
          for (int y = bands[2 * r]; y < bands[2 * r] + bands[2 * r + 1]; ++y)
            owners.rowOwner[y] = r;
        const compositor::Fragment mine = forwardVolume(comm, renderer, tree, depth, out.volume,
                                                        out.forward, forwardProgress, &owners);
        laps.lap("volume", false);
        if (!band.owned.empty()) composeVolume(shaded, mine, 0);
        joinedHere = true;
      } else {
        compositor::Fragment part =
            forwardVolume(comm, renderer, tree, depth, out.volume, out.forward, forwardProgress);
        laps.lap("volume", false);
        joined = compositor::composite(comm, std::move(part), compositor::Operator::kSum, {},
                                       config.compositor);
      }
    } else {
      compositor::Fragment part = renderer.renderVolumeFragment(depth, out.volume);
      laps.lap("volume", false);
      const glm::vec3 eye = config.camera.position;
      joined = compositor::composite(comm, std::move(part), compositor::Operator::kOver,
                                     tree.frontToBack({eye.x, eye.y, eye.z}), config.compositor);
    }
    if (!joinedHere) {
      // The composite's bands differ from the G-buffer's (over follows the brick order, and the
      // plan may differ with the bytes): its rows for this rank's band from their owners.
      const compositor::BandWithHalo rows = compositor::fetchRows(comm, joined, band.owned);
      if (!band.owned.empty()) composeVolume(shaded, rows.pixels, 0);
      out.compositeBytes += joined.stats.bytesSent;
      out.compositeBytesReadInPlace += joined.stats.bytesReadInPlace;
    }
    laps.lap("volume-composite", false);
  }

  // 8. Gather ("wait" is load imbalance, "gather" the transfer).
  comm.barrier();
  laps.lap("wait", false);
  // After the wait, so its all-reduce does not hide the imbalance.
  out.logAverage = logAverageLuminance(comm, shaded, config.tonemap.exposure);
  laps.lap("log-average", false);
  out.image = compositor::gatherRegions(comm, shaded, band.owned, config.image.width,
                                        config.image.height, root);
  laps.lap("gather", false);
  laps.finish();
  out.bytesSent = comm.bytesSent() - sentBefore;
  return out;
}

}  // namespace cl
