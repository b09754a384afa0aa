#include "compositor/halo.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "compositor/tags.hpp"
#include "core/check.hpp"
#include "mpi/requests.hpp"

namespace cl::compositor {

namespace {

struct Rows {
  int y0 = 0, y1 = 0;
  [[nodiscard]] bool empty() const { return y1 <= y0; }
};

Rows intersect(Rows a, Rows b) {
  return {std::max(a.y0, b.y0), std::min(a.y1, b.y1)};
}

}  // namespace

BandWithHalo fetchRows(const mpi::Communicator& given, const Composited& part,
                       const Region& wanted) {
  const mpi::Communicator& comm = given.isolated();
  const int P = comm.size(), me = comm.rank();
  // Full-width rows: the frame's width, from whichever of the two this rank has.
  const int width = std::max(part.owned.width, wanted.width);
  CL_CHECK(part.owned.empty() || wanted.empty() || part.owned.width == wanted.width);
  const PixelLayout& layout = part.pixels.layout();
  // Every rank's band and the rows it wants, known to all.
  std::vector<int> rows(4 * static_cast<std::size_t>(P), 0);
  if (!part.owned.empty()) {
    rows[4 * me] = part.owned.y;
    rows[4 * me + 1] = part.owned.y + part.owned.height;
  }
  if (!wanted.empty()) {
    rows[4 * me + 2] = wanted.y;
    rows[4 * me + 3] = wanted.y + wanted.height;
  }
  comm.allreduce(std::span<int>(rows), mpi::ReduceOp::kSum);
  auto band = [&](int r) { return Rows{rows[4 * r], rows[4 * r + 1]}; };
  auto need = [&](int r) { return Rows{rows[4 * r + 2], rows[4 * r + 3]}; };

  BandWithHalo out;
  const Rows mine = band(me), want = need(me);
  const std::size_t rowBytes = static_cast<std::size_t>(width) * layout.pixelBytes();
  if (!want.empty()) {
    out.rows = {0, want.y0, width, want.y1 - want.y0};
    out.pixels = Fragment(width, out.rows.height, layout);
    const Rows local = intersect(want, mine);
    if (!local.empty())
      std::memcpy(out.pixels.pixel(0, local.y0 - want.y0), part.pixels.pixel(0, local.y0 - mine.y0),
                  static_cast<std::size_t>(local.y1 - local.y0) * rowBytes);
  }
  mpi::RequestSet messages(comm);
  for (int r = 0; r < P; ++r) {
    if (r == me) continue;
    const Rows from = intersect(want, band(r));  // rows r owns that I want
    if (!from.empty())
      messages.recv(std::span(out.pixels.pixel(0, from.y0 - want.y0),
                              static_cast<std::size_t>(from.y1 - from.y0) * rowBytes),
                    r, tags::kHalo);
    const Rows to = intersect(need(r), mine);  // rows I own that r wants
    if (!to.empty())
      messages.send(std::span(part.pixels.pixel(0, to.y0 - mine.y0),
                              static_cast<std::size_t>(to.y1 - to.y0) * rowBytes),
                    r, tags::kHalo);
  }
  messages.waitAll();
  return out;
}

BandWithHalo exchangeHalo(const mpi::Communicator& comm, const Composited& part, int height,
                          int halo) {
  CL_CHECK_GE(halo, 0);
  Region wanted;
  if (!part.owned.empty()) {
    const int y0 = std::max(part.owned.y - halo, 0);
    const int y1 = std::min(part.owned.y + part.owned.height + halo, height);
    wanted = {0, y0, part.owned.width, y1 - y0};
  }
  return fetchRows(comm, part, wanted);
}

}  // namespace cl::compositor
