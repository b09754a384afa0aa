#include "node/frame.hpp"

#include "compositor/block_interleave.hpp"
#include "compositor/gather.hpp"
#include "mpi/tile_grid.hpp"
#include "node/log_average.hpp"
#include "node/pass_timer.hpp"

namespace cl {

FrameResult renderFrame(const mpi::Communicator& comm, Renderer& renderer, const Config& config,
                        int root) {
  const int width = config.image.width, height = config.image.height;
  const std::uint64_t sentBefore = comm.bytesSent();
  FrameResult out;
  const std::vector<Region> tiles = mpi::tileRegions(comm.size(), width, height);
  out.region = tiles[comm.rank()];
  // The medium's cost follows where it lies on screen, not the tiles: it is traced over blocks
  // dealt round-robin over all ranks, then each pixel goes to its tile.
  const compositor::BlockInterleave volumeWork(width, height, comm.size());
  RegionResult tile = renderer.render(out.region, volumeWork, comm.rank());
  out.passes = std::move(tile.passes);
  out.volume = tile.volume;

  // "wait" is load imbalance (time until the slowest rank is done), "gather" the transfer itself.
  PassTimer laps(out.passes, &renderer.passObserver());
  comm.barrier();
  laps.lap("wait", false);
  if (renderer.hasVolume()) {
    const compositor::Fragment medium =
        compositor::redistribute(comm, volumeWork, tile.volumeBlocks, tiles);
    composeVolume(tile.image, medium, 0);
    laps.lap("volume-exchange", false);
  }
  // After the wait, so its all-reduce does not hide the imbalance.
  out.logAverage = logAverageLuminance(comm, tile.image, config.tonemap.exposure);
  laps.lap("log-average", false);
  out.image = compositor::gatherRegions(comm, tile.image, out.region, width, height, root);
  laps.lap("gather", false);
  out.bytesSent = comm.bytesSent() - sentBefore;
  return out;
}

}  // namespace cl
