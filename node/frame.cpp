#include "node/frame.hpp"

#include <chrono>

#include "compositor/gather.hpp"
#include "mpi/tile_grid.hpp"

namespace cl {

FrameResult renderFrame(const mpi::Communicator& comm, Renderer& renderer, const Config& config,
                        int root) {
  const int width = config.image.width, height = config.image.height;
  const std::uint64_t sentBefore = comm.bytesSent();
  FrameResult out;
  out.region = mpi::tileRegions(comm.size(), width, height)[comm.rank()];
  RegionResult tile = renderer.render(out.region);
  out.passes = std::move(tile.passes);

  // "wait" is load imbalance (time until the slowest rank is done), "gather" the transfer itself.
  auto lap = [start = std::chrono::steady_clock::now()]() mutable {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start).count();
    start = now;
    return ms;
  };
  comm.barrier();
  out.passes.push_back({"wait", lap()});
  out.image = compositor::gatherRegions(comm, tile.image, out.region, width, height, root);
  out.passes.push_back({"gather", lap()});
  out.bytesSent = comm.bytesSent() - sentBefore;
  return out;
}

}  // namespace cl
