#pragma once
// One frame across the ranks of a communicator, tile mode: each rank renders its tile of the image
// (mpi/tile_grid) and the root gathers the tiles (compositor/gather).
#include <cstdint>
#include <string>
#include <vector>

#include "compositor/image.hpp"
#include "mpi/communicator.hpp"
#include "mpi/region.hpp"
#include "mpi/work_counter.hpp"
#include "node/renderer.hpp"

namespace cl {

struct FrameResult {
  compositor::Image image;           // the whole frame, on the root only
  Region region;                     // the tile this rank rendered
  std::vector<PassTime> passes;      // this rank's, "gather" included
  std::uint64_t bytesSent = 0;       // by this rank during the frame
  std::string compositePlan;         // brick mode: the compositing strategy as run
  std::uint64_t compositeBytes = 0;  // brick mode: bytes this rank sent compositing
  double logAverage = 1.0;           // of the whole frame's exposed luminance, on every rank
  VolumeCounters volume;             // this rank's volume work
};

// The medium's blocks are traced in chunks spread over the whole frame. With `deal`, a counter
// made once for all frames on `comm`, each rank takes chunks (kChunksPerRank per rank) as it
// becomes free, so a slower rank traces less; without, each rank traces one fixed chunk. The
// output is the same either way, bit for bit.
inline constexpr int kChunksPerRank = 16;
[[nodiscard]] FrameResult renderFrame(const mpi::Communicator& comm, Renderer& renderer,
                                      const Config& config, int root = 0,
                                      mpi::WorkCounter* deal = nullptr);

}  // namespace cl
