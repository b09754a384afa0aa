#pragma once
// The --stats JSON: per rank and per pass the time, the bytes each rank sent, its GL renderer,
// and the resolved config.
#include <nlohmann/json.hpp>

#include "mpi/communicator.hpp"
#include "node/frame.hpp"
#include "node/gl/egl_context.hpp"

namespace cl {

// This rank's entry.
[[nodiscard]] nlohmann::json rankStats(const mpi::Communicator& world, int localRank,
                                       const gl::ContextInfo& gl, const FrameResult& frame);

// Collective: gathers every rank's entry; the root gets the whole document, the others null.
[[nodiscard]] nlohmann::json gatherStats(const mpi::Communicator& world, const nlohmann::json& mine,
                                         const Config& config, std::size_t triangles,
                                         double totalMilliseconds);

}  // namespace cl
