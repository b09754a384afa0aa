#pragma once
// One frame in brick mode (sort-last): each rank draws only its brick's triangles. Shadow maps are
// combined with a minimum over ranks; G-buffers are depth-composited (compositor/strategy), so
// each rank owns a band of the composited frame; lighting runs on each band; the bands are
// gathered to the root.
#include "compositor/strategy.hpp"
#include "mpi/communicator.hpp"
#include "node/frame.hpp"
#include "node/renderer.hpp"

namespace cl {

[[nodiscard]] FrameResult renderBrickFrame(const mpi::Communicator& comm, Renderer& renderer,
                                           const Config& config, int root = 0);

}  // namespace cl
