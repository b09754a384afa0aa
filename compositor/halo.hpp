#pragma once
// Halo exchange for owned bands: screen-space passes after compositing (ambient occlusion, post
// filters) read a few rows beyond the band a rank owns. Each rank receives those rows from the
// ranks that own them — however thin their bands, several neighbours if need be.
#include "compositor/fragment.hpp"
#include "compositor/strategy.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

struct BandWithHalo {
  Region rows;      // full-width rows of the frame: the owned band ± halo, clipped to the frame
  Fragment pixels;  // rows.width × rows.height
};

// Collective: the full-width rows `wanted` of the frame (empty: none) from the ranks that own
// them in `part` (as composite() left it) — e.g. another composite's bands.
[[nodiscard]] BandWithHalo fetchRows(const mpi::Communicator& comm, const Composited& part,
                                     const Region& wanted);

// Collective. `part` as composite() left it (bands of whole rows); `height` the frame's. A rank
// that owns nothing gets an empty result.
[[nodiscard]] BandWithHalo exchangeHalo(const mpi::Communicator& comm, const Composited& part,
                                        int height, int halo);

}  // namespace cl::compositor
