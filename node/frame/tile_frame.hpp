#pragma once
// One frame across the ranks of a communicator, tile mode: each rank renders its tile of the image
// (mpi/tile_grid) and the root gathers the tiles (compositor/gather).
#include <cstdint>
#include <string>
#include <vector>

#include "compositor/image.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"
#include "mpi/work_counter.hpp"
#include "node/frame/forward_rounds.hpp"
#include "node/render/renderer.hpp"

namespace cl {

struct FrameResult {
  compositor::Image image;                      // the whole frame, on the root only
  Region region;                                // the tile this rank rendered
  std::vector<PassTime> passes;                 // this rank's, "gather" included
  std::uint64_t bytesSent = 0;                  // by this rank during the frame
  std::string compositePlan;                    // brick mode: the compositing strategy as run
  std::uint64_t compositeBytes = 0;             // brick mode: bytes this rank sent compositing
  std::uint64_t compositeBytesReadInPlace = 0;  // … and read in place from node partners
  double logAverage = 1.0;  // of the whole frame's exposed luminance, on every rank
  VolumeCounters volume;    // this rank's volume work
  ForwardStats forward;     // brick mode with forwarding: the rounds and this rank's paths
};

// The medium's blocks are traced in chunks spread over the whole frame (chunk c: the 8×8 blocks
// k ≡ c mod the chunk count): as many as make chunks of at least kMinChunkBlocks blocks, between
// one and kMaxChunksPerRank a rank, the same number for every rank. With `deal`, a counter made
// once for all frames on `comm`, each rank takes chunks as it becomes free, so a slower rank traces
// less; without, rank r traces chunks r, r + N, …. The output is the same either way, bit for bit.
// Chunks also keep llvmpipe's batches of samples long (batches last about ¼ s; the figures are in
// bench/README.md, frame_bench).
inline constexpr int kMaxChunksPerRank = 16;
inline constexpr int kMinChunkBlocks = 256;
[[nodiscard]] int volumeChunkCount(int width, int height, int ranks);
[[nodiscard]] FrameResult renderFrame(const mpi::Communicator& comm, Renderer& renderer,
                                      const Config& config, int root = 0,
                                      mpi::WorkCounter* deal = nullptr);

}  // namespace cl
