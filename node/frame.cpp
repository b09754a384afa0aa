#include "node/frame.hpp"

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
  out.region = mpi::tileRegions(comm.size(), width, height)[comm.rank()];
  RegionResult tile = renderer.render(out.region);
  out.passes = std::move(tile.passes);
  out.volume = tile.volume;

  // "wait" is load imbalance (time until the slowest rank is done), "gather" the transfer itself.
  PassTimer laps(out.passes, &renderer.passObserver());
  comm.barrier();
  laps.lap("wait", false);
  // After the wait, so its all-reduce does not hide the imbalance.
  out.logAverage = logAverageLuminance(comm, tile.image, config.tonemap.exposure);
  laps.lap("log-average", false);
  out.image = compositor::gatherRegions(comm, tile.image, out.region, width, height, root);
  laps.lap("gather", false);
  out.bytesSent = comm.bytesSent() - sentBefore;
  return out;
}

}  // namespace cl
