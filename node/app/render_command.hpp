#pragma once
// `clusterlight render`: set-up (config, scene, GL, volume, GPU resources), the sequence of
// frames, each frame's files, and the report. Every rank runs it with the same options.
#include <string>
#include <vector>

#include "mpi/communicator.hpp"

namespace cl {

struct RenderOptions {
  std::string config;  // empty: the embedded default
  std::string output;  // empty: out/<config name>.exr
  std::vector<std::string> sets;
  std::string mode;
  std::string strategy;
  std::string stats;
  bool quiet = false;
  bool verbose = false;
};

// Returns the exit status; throws on failure (main turns it into the job's end).
int runRender(const mpi::Communicator& world, RenderOptions options);

// Where frame `index` of a sequence of `frames` goes: OUT.exr itself for a still, OUT.0007.exr
// (and OUT.0007.png) in a sequence.
[[nodiscard]] std::string framePath(const std::string& exr, int index, int frames);

}  // namespace cl
