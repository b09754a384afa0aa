#pragma once
// The --stats JSON: per rank and per pass the time, the bytes each rank sent, its GL renderer,
// and the resolved config.
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "mpi/communicator.hpp"
#include "node/frame.hpp"
#include "node/gl/egl_context.hpp"

namespace cl {

// This rank's entry.
[[nodiscard]] nlohmann::ordered_json rankStats(
    const mpi::Communicator& world, int localRank, const gl::ContextInfo& gl,
    const FrameResult& frame,
    std::size_t triangles);  // the triangles this rank drew

// Collective: gathers every rank's entry; the root gets the whole document, the others null.
[[nodiscard]] nlohmann::ordered_json gatherStats(const mpi::Communicator& world,
                                                 const nlohmann::ordered_json& mine,
                                                 const Config& config, std::size_t triangles,
                                                 double totalMilliseconds);

// From a gathered document: every pass (in the order ranks ran them) with its slowest rank's time.
[[nodiscard]] std::vector<std::pair<std::string, double>> slowestPasses(
    const nlohmann::ordered_json& stats);

}  // namespace cl
