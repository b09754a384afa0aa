#include "node/frame/tile_frame.hpp"

#include <algorithm>

#include "compositor/gather.hpp"
#include "compositor/redistribute.hpp"
#include "core/check.hpp"
#include "decomp/tile_grid.hpp"
#include "node/frame/log_average.hpp"
#include "node/render/pass_timer.hpp"

namespace cl {

int volumeChunkCount(int width, int height, int ranks) {
  const decomp::BlockInterleave blocks(width, height, 1);
  // A multiple of the ranks, so that the fixed deal is even.
  return ranks * std::clamp(blocks.blockCount() / (kMinChunkBlocks * ranks), 1, kMaxChunksPerRank);
}

FrameResult renderFrame(const mpi::Communicator& comm, Renderer& renderer, const Config& config,
                        int root, mpi::WorkCounter* deal) {
  const int width = config.image.width, height = config.image.height;
  const std::uint64_t sentBefore = comm.bytesSent();
  FrameResult out;
  const std::vector<Region> tiles = decomp::tileRegions(comm.size(), width, height);
  out.region = tiles[comm.rank()];
  // The medium's cost follows where it lies on screen, not the tiles: it is traced over chunks of
  // blocks spread over the whole frame (chunk c: the blocks k ≡ c mod the chunk count), then each
  // pixel goes to its tile.
  const int chunkCount = volumeChunkCount(width, height, comm.size());
  const decomp::BlockInterleave chunks(width, height, chunkCount);
  int fixed = comm.rank() - comm.size();
  const VolumeDeal volumeDeal{chunks, [&] {
                                if (deal) return deal->next(chunkCount);
                                fixed += comm.size();
                                return fixed < chunkCount ? fixed : -1;
                              }};
  RegionResult tile = renderer.render(out.region, volumeDeal);
  out.passes = std::move(tile.passes);
  out.volume = tile.volume;

  // "wait" is load imbalance (time until the slowest rank is done), "gather" the transfer itself.
  PassTimer laps(out.passes, &renderer.passObserver(), false);
  comm.barrier();
  laps.lap("wait", false);
  if (deal) deal->frameDone();  // every rank has drawn its last chunk
  if (renderer.hasVolume()) {
    // Who traced which chunk: each rank marks its own.
    std::vector<int> owners(static_cast<std::size_t>(chunkCount), -1);
    for (int c : tile.volumeChunkIds) owners[c] = comm.rank();
    comm.allreduce(std::span<int>(owners), mpi::ReduceOp::kMax);
    CL_CHECK(std::is_sorted(tile.volumeChunkIds.begin(), tile.volumeChunkIds.end()));
    const compositor::Fragment medium =
        compositor::redistribute(comm, chunks, owners, tile.volumeChunks, volumeLayout(), tiles);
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
