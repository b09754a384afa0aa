#pragma once
// Moves the pixels of a pass traced in interleaved blocks (decomp/block_interleave.hpp) to the
// ranks whose regions hold them.
#include <span>

#include "compositor/fragment.hpp"
#include "core/region.hpp"
#include "decomp/block_interleave.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

// Collective. `compact`: this rank's blocks of a pass's output, compactWidth() ×
// compactHeight(rank) pixels of one layout. `regions`: every rank's region, the same on all ranks
// (they need not tile the frame). Returns this rank's region, each pixel from the rank that traced
// it; exactly the bytes traced, no arithmetic.
[[nodiscard]] Fragment redistribute(const mpi::Communicator& comm,
                                    const decomp::BlockInterleave& plan, const Fragment& compact,
                                    std::span<const Region> regions);

// The same for a pass traced in chunks that ranks took as they became free (mpi/work_counter):
// `plan` has one "rank" per chunk — chunk c is the blocks k ≡ c (mod plan.ranks()) — and chunk c
// was traced by rank owners[c] (the same list on every rank). `chunks`: this rank's compact
// images in increasing chunk order, chunk c's compactWidth() × compactHeight(c), of `layout`.
[[nodiscard]] Fragment redistribute(const mpi::Communicator& comm,
                                    const decomp::BlockInterleave& plan,
                                    std::span<const int> owners, std::span<const Fragment> chunks,
                                    const PixelLayout& layout, std::span<const Region> regions);

}  // namespace cl::compositor
