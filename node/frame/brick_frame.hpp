#pragma once
// One frame in brick mode (sort-last): each rank draws only its brick's triangles. Shadow maps are
// combined with a minimum over ranks; G-buffers are depth-composited (compositor/strategy), so
// each rank owns a band of the composited frame; lighting runs on each band; the bands are
// gathered to the root. With a volume: the light map's shares are summed over the bricks (on the
// renderer's first frame only: the sun and the volume stay; surfaces see the volume's shadow
// through it); after lighting, every rank learns the whole composited depth, and the volume is
// traced with multiple scattering, paths forwarded between the bricks (node/frame/
// forward_rounds.hpp), the ranks' deposits joined with sum — or, with volume.brick_scattering =
// "single", each brick's single scattering over the frame joined with over in front-to-back
// brick order; either onto the same bands.
#include "compositor/strategy.hpp"
#include "decomp/kd_tree.hpp"
#include "mpi/communicator.hpp"
#include "node/frame/forward_rounds.hpp"
#include "node/frame/tile_frame.hpp"
#include "node/render/renderer.hpp"

namespace cl {

[[nodiscard]] FrameResult renderBrickFrame(const mpi::Communicator& comm, Renderer& renderer,
                                           const Config& config, const decomp::KdTree& tree,
                                           int root = 0,
                                           const ForwardProgress& forwardProgress = {});

}  // namespace cl
