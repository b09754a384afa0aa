#pragma once
// Gather of owned regions to one rank: the last step of a frame in every mode.
#include <cstddef>

#include "compositor/image.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

// Each rank passes its region of a width × height frame (empty allowed) as rows of
// `pixelBytes`-byte pixels; the root passes the frame's storage, which the regions must tile
// exactly (checked). Each region travels once, straight into its place.
void gatherRows(const mpi::Communicator& comm, const std::byte* region, const Region& where,
                std::size_t pixelBytes, std::byte* frame, int width, int height, int root);

// The same for images of float channels: the root gets the assembled frame, the others an empty
// image.
[[nodiscard]] Image gatherRegions(const mpi::Communicator& comm, const Image& tile,
                                  const Region& region, int width, int height, int root);

}  // namespace cl::compositor
