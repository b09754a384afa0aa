#pragma once
// Gather of owned regions to one rank: the last step of a frame in every mode.
#include "compositor/image.hpp"
#include "mpi/communicator.hpp"
#include "mpi/region.hpp"

namespace cl::compositor {

// Each rank passes the image of its region of a width × height frame (an empty region is
// allowed). The root gets the assembled frame; regions must tile it exactly (checked). Other
// ranks get an empty image.
[[nodiscard]] Image gatherRegions(const mpi::Communicator& comm, const Image& tile,
                                  const Region& region, int width, int height, int root);

}  // namespace cl::compositor
