#pragma once
// The --stats JSON: per rank and per pass the time, the bytes each rank sent, its GL renderer,
// and the resolved config. A sequence adds each frame's passes and the split a user quotes: the
// first frame (lazily created targets, cold caches) and the steady state (the mean of the rest),
// each pass at its slowest rank.
#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "mpi/communicator.hpp"
#include "node/frame/tile_frame.hpp"
#include "node/gl/egl_context.hpp"

namespace cl {

// One frame as one rank saw it.
struct FrameRecord {
  FrameResult result;        // its image dropped once written: the passes, bytes and counters
  double wallMs = 0.0;       // render to gathered frame, on this rank
  double postMs = 0.0;       // root: post-processing
  double writeMs = 0.0;      // root: writing the EXR and the PNG (on the writer's thread)
  double writeWaitMs = 0.0;  // root: waiting for files (writing behind: the previous frame's)
};

[[nodiscard]] inline double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// This rank's entry: its first frame's figures, and with more than one frame each frame's passes.
[[nodiscard]] nlohmann::ordered_json rankStats(const mpi::Communicator& world, int localRank,
                                               const gl::ContextInfo& gl,
                                               const std::vector<FrameRecord>& frames,
                                               std::size_t triangles);  // this rank drew

// Collective: gathers every rank's entry; the root gets the whole document (its own records give
// the frames' wall, post and write times), the others null.
[[nodiscard]] nlohmann::ordered_json gatherStats(const mpi::Communicator& world,
                                                 const nlohmann::ordered_json& mine,
                                                 const std::vector<FrameRecord>& frames,
                                                 const Config& config, std::size_t triangles,
                                                 double setupMilliseconds,
                                                 double totalMilliseconds);

// From a gathered document: every pass (in the order ranks ran them) with its slowest rank's
// time in the first frame, and in the steady state (0 for a still).
struct PassRow {
  std::string name;
  double firstMs = 0.0, steadyMs = 0.0;
};
[[nodiscard]] std::vector<PassRow> passTable(const nlohmann::ordered_json& stats);

// The table the CLI prints: a still's passes, or a sequence's first frame beside its steady state.
void printPassTable(const nlohmann::ordered_json& stats);

}  // namespace cl
