#include "compositor/transport.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

#include "compositor/fragment.hpp"
#include "compositor/run_length.hpp"
#include "core/check.hpp"
#include "core/errors.hpp"
#include "mpi/simulation.hpp"

namespace cl::compositor {

namespace {

// A piece is sent encoded only where its encoding takes at most this share of its raw bytes: past
// that, encoding (a copy of the active pixels on the sender) costs more than the bytes it saves.
constexpr double kEncodedShare = 2.0 / 3.0;

// The encoder's cost over `pixels` active pixels, measured on a row of active pixels.
void chargeEncoding(const PixelLayout& layout, std::size_t pixels) {
  mpi::chargeCompute("encode:" + std::to_string(layout.pixelBytes()), pixels,
                     [&layout](std::size_t n) -> std::function<void()> {
                       auto rows = std::make_shared<Fragment>(static_cast<int>(n), 1, layout);
                       if (layout.depth() >= 0)
                         for (std::size_t i = 0; i < n; ++i)
                           rows->set(static_cast<int>(i), 0, layout.depth(),
                                     1.0f + static_cast<float>(i % 1000));
                       auto out = std::make_shared<ByteBuffer>();
                       return [&layout, rows, out, n] {
                         out->clear();
                         encodeActiveRows(layout, rows->bytes().data(), static_cast<int>(n), 1,
                                          {0, 0, static_cast<int>(n), 1}, *out);
                       };
                     });
}

}  // namespace

Region activeIn(const Band& b, int r0, int r1) {
  const int top = std::max(r0, b.active.y), bottom = std::min(r1, b.active.y + b.active.height);
  if (b.active.empty() || bottom <= top) return Region{0, 0, 0, 0};
  return Region{b.active.x, top - r0, b.active.width, bottom - top};
}

bool Transport::shareable(const mpi::Communicator& comm, const Band& band, std::size_t rowBytes) {
  const auto* memory = dynamic_cast<FrameMemory*>(band.own.get_allocator().source);
  const std::size_t bytes = static_cast<std::size_t>(band.y1 - band.y0) * rowBytes;
  return memory != nullptr && memory->window().comm().congruent(comm) &&
         memory->offsetOf(band.data, bytes).has_value();
}

Transport::Transport(const mpi::Communicator& comm, const PixelLayout& layout, int width,
                     int height, const Band& band, bool compress, bool shareable, bool anyShareable)
    : comm_(comm),
      layout_(layout),
      width_(width),
      height_(height),
      rowBytes_(static_cast<std::size_t>(width) * layout.pixelBytes()),
      compress_(compress),
      nodes_(anyShareable ? comm.size() : 0, -1),
      finished_(comm) {
  memory_ = dynamic_cast<FrameMemory*>(band.own.get_allocator().source);
  shareable_ = shareable;
  CL_CHECK(!shareable_ || anyShareable);
  if (shareable_) nodes_[comm.rank()] = memory_->window().nodeOf(comm.rank());
  // Which partners can be read in place: every rank's node, an all-reduce of N ids — needed only
  // where some rank's band is in shared memory (the caller's one-int all-reduce has asked: at
  // thousands of ranks by message the N-id one cost more than the compositing, docs/scale.md).
  if (anyShareable) comm.allreduce(std::span<std::int32_t>(nodes_), mpi::ReduceOp::kMax);
}

bool Transport::inPlaceWith(int rank) const {
  return shareable_ && nodes_[rank] == nodes_[comm_.rank()] && rank != comm_.rank();
}

Transport::Outgoing Transport::payload(const Band& b, int r0, int r1) {
  const std::byte* first = b.data + static_cast<std::size_t>(r0 - b.y0) * rowBytes_;
  const std::size_t bytes = static_cast<std::size_t>(r1 - r0) * rowBytes_;
  if (!compress_) return {{first, bytes}, true};
  const Region active = activeIn(b, r0, r1);
  const auto limit = static_cast<std::size_t>(bytes * kEncodedShare);
  if (mpi::approximating()) return approximatedPayload(b, r0, r1, active, limit);
  ByteBuffer encoded;
  if (!encodeActiveRowsWithin(layout_, first, width_, r1 - r0, active, limit, encoded))
    return {{first, bytes}, true};
  outgoing_.push_back(std::move(encoded));
  return {outgoing_.back(), false};
}

// A simulation that approximates: the encoder's output from the band's mask (its pixels hold
// nothing), charged per pixel the real encoder would have read (all of the active rectangle, or up
// to the row where the encoding passed the limit). Its run table lies in the buffer's private
// prefix (mpi/simulation.hpp), which messages carry; a raw piece carries its run table there too.
Transport::Outgoing Transport::approximatedPayload(const Band& b, int r0, int r1,
                                                   const Region& active, std::size_t limit) {
  const std::size_t first = static_cast<std::size_t>(r0 - b.y0) * width_;
  const std::size_t pixels = static_cast<std::size_t>(r1 - r0) * width_;
  const ActiveMask mask = b.mask.slice(first, pixels);
  ByteBuffer out;
  std::size_t scanned = 0;
  const bool fits = encodeMaskWithin(layout_, mask, width_, r1 - r0, active, limit, out, &scanned);
  chargeEncoding(layout_, scanned);
  if (fits) {
    std::uint32_t runs = 0;
    std::memcpy(&runs, out.data(), 4);
    const std::size_t table = 4 + 8 * static_cast<std::size_t>(runs);
    const std::size_t room = std::min(out.size(), mpi::kPrivateBytes);
    if (table > room)
      throw InternalError("simulation: a piece's run table of " + std::to_string(table) +
                          " bytes passes its buffer's private " + std::to_string(room));
    outgoing_.push_back(std::move(out));
    return {outgoing_.back(), false};
  }
  // Raw: the rows' bytes (which hold nothing) in a buffer of their own, the run table first where
  // it fits; where it does not, the receiver takes the piece's active rectangle as all active.
  const std::vector<std::byte> table = mask.runTable(pixels);
  const std::size_t room = std::min(pixels * layout_.pixelBytes(), mpi::kPrivateBytes);
  ByteBuffer raw;
  raw.resize(pixels * layout_.pixelBytes());
  const bool carried = table.size() <= room;
  if (carried) std::memcpy(raw.data(), table.data(), table.size());
  outgoing_.push_back(std::move(raw));
  return {outgoing_.back(), true, carried};
}

std::vector<std::vector<Transport::Step>> Transport::schedule(std::size_t n, int self) {
  const std::size_t k = n + 1;
  if (self < 0 || n <= kExchangeWindow) {
    std::vector<Step> all;
    for (std::size_t j = 0; j < n; ++j) all.push_back({j, j});
    return {all};
  }
  const auto me = static_cast<std::size_t>(self);
  CL_CHECK_LT(me, k);
  // Member g of the group is partner g, or g − 1 past this rank.
  auto partner = [me](std::size_t g) { return g < me ? g : g - 1; };
  std::vector<std::vector<Step>> batches;
  for (std::size_t s0 = 1; s0 < k; s0 += kExchangeWindow) {
    std::vector<Step> batch;
    for (std::size_t s = s0; s < std::min(k, s0 + kExchangeWindow); ++s)
      batch.push_back({partner((me + s) % k), partner((me + k - s) % k)});
    batches.push_back(std::move(batch));
  }
  return batches;
}

std::vector<ReceivedPiece> Transport::exchange(const Band& band, const std::vector<int>& partners,
                                               const std::vector<std::pair<int, int>>& sendRows,
                                               std::size_t receiveBytes, int tag, int self) {
  const std::size_t n = partners.size();
  std::vector<ReceivedPiece> pieces(n);
  bool anyInPlace = false;
  for (std::size_t j = 0; j < n; ++j) {
    pieces[j].inPlace = inPlaceWith(partners[j]);
    pieces[j].withHeader = compress_ || pieces[j].inPlace;
    anyInPlace |= pieces[j].inPlace;
  }
  std::vector<Outgoing> sends;
  for (std::size_t j = 0; j < n; ++j) {
    const auto [r0, r1] = sendRows[j];
    sends.push_back(pieces[j].inPlace
                        ? Outgoing{{band.data + static_cast<std::size_t>(r0 - band.y0) * rowBytes_,
                                    static_cast<std::size_t>(r1 - r0) * rowBytes_},
                                   true}
                        : payload(band, r0, r1));
  }
  std::vector<std::uint64_t> sizes(n, receiveBytes);
  for (ReceivedPiece& p : pieces) p.active = {0, 0, width_, height_};
  std::vector<PieceHeader> ours(n), theirs(n);
  received_.assign(n, ByteBuffer());
  // My rows are stored before any partner hears they are ready.
  if (anyInPlace) memory_->window().sync();
  // One batch: every partner at once. Past kExchangeWindow partners, the headers go in batches of
  // the pairwise schedule (schedule()), each completed before the next, and then the pieces in
  // the schedule's order through a sliding window of kExchangeWindow receives and as many sends.
  const std::vector<std::vector<Step>> batches = schedule(n, self);
  const bool whole = batches.size() == 1;
  for (const std::vector<Step>& batch : batches) {
    // Compressed, headers and pieces are posted together: the only wait before the pieces move
    // is for the partners' headers, which travel eagerly. Raw pieces over MPI go without one.
    mpi::RequestSet outbound(comm_);
    mpi::RequestSet headers(comm_);
    bool anyHeader = false;
    for (const Step& step : batch) {
      const std::size_t j = step.to;
      if (!pieces[j].withHeader) continue;
      const auto [r0, r1] = sendRows[j];
      const Region a = activeIn(band, r0, r1);
      const std::uint64_t at =
          pieces[j].inPlace ? *memory_->offsetOf(sends[j].bytes.data(), sends[j].bytes.size()) : 0;
      ours[j] = {
          sends[j].bytes.size(),    at, a.x, a.y + r0, a.width, a.height, sends[j].raw ? 1 : 0,
          sends[j].runTable ? 1 : 0};
      outbound.send(std::as_bytes(std::span(&ours[j], 1)), partners[j], tag);
      if (whole && !pieces[j].inPlace) outbound.send(sends[j].bytes, partners[j], tag + 1);
    }
    for (const Step& step : batch) {
      const std::size_t j = step.from;
      if (!pieces[j].withHeader) continue;
      anyHeader = true;
      headers.recv(std::as_writable_bytes(std::span(&theirs[j], 1)), partners[j], tag);
    }
    if (anyHeader) headers.waitAll();
    if (anyInPlace) memory_->window().sync();  // the partners' stores, now visible here
    mpi::RequestSet data(comm_);
    for (const Step& step : batch) {
      const std::size_t j = step.from;
      if (pieces[j].withHeader) {
        sizes[j] = theirs[j].bytes;
        pieces[j].active = {theirs[j].x, theirs[j].y, theirs[j].width, theirs[j].height};
        pieces[j].raw = theirs[j].raw != 0;
        pieces[j].runTable = theirs[j].runTable != 0;
      }
      if (pieces[j].inPlace) {
        const std::span<const std::byte> segment = memory_->window().of(partners[j]);
        CL_CHECK_LE(theirs[j].offset + sizes[j], segment.size());
        pieces[j].bytes = segment.subspan(theirs[j].offset, sizes[j]);
        continue;
      }
      received_[j].resize(sizes[j]);
      pieces[j].bytes = received_[j];
      if (whole) data.recv(received_[j], partners[j], tag + 1);
    }
    // Raw: the receives posted before the sends (sending first was slower, measured).
    if (whole && !compress_)
      for (const Step& step : batch)
        if (!pieces[step.to].inPlace)
          outbound.send(sends[step.to].bytes, partners[step.to], tag + 1);
    data.waitAll();
    outbound.waitAll();
  }
  if (!whole) {
    // The pieces by message, in the schedule's order: receive j is posted once fewer than
    // kExchangeWindow receives are in flight, send j likewise — a step's messages wait only for
    // the window to move, never for a whole batch. (Step s's send and receive depend only on the
    // completion of steps before s − kExchangeWindow, on every rank: no cycle.)
    std::vector<std::size_t> from, to;
    for (const std::vector<Step>& batch : batches)
      for (const Step& step : batch) {
        if (!pieces[step.to].inPlace) to.push_back(step.to);
        if (!pieces[step.from].inPlace) from.push_back(step.from);
      }
    mpi::RequestWindow window(comm_, 2 * kExchangeWindow);
    std::size_t nextFrom = 0, nextTo = 0, receiving = 0, sending = 0;
    auto post = [&] {
      for (; receiving < kExchangeWindow && nextFrom < from.size(); ++receiving, ++nextFrom)
        window.recv(received_[from[nextFrom]], partners[from[nextFrom]], tag + 1, from[nextFrom]);
      for (; sending < kExchangeWindow && nextTo < to.size(); ++sending, ++nextTo)
        window.send(sends[to[nextTo]].bytes, partners[to[nextTo]], tag + 1, n + to[nextTo]);
    };
    post();
    for (std::size_t id = window.waitAny(); id != mpi::RequestWindow::kNone;
         id = window.waitAny()) {
      if (id < n)
        --receiving;
      else
        --sending;
      post();
    }
  }
  outgoing_.clear();
  return pieces;
}

void Transport::doneReading(const std::vector<int>& partners,
                            const std::vector<ReceivedPiece>& pieces, int tag) {
  for (std::size_t j = 0; j < partners.size(); ++j) {
    if (!pieces[j].inPlace) continue;
    finished_.send({}, partners[j], tag + 1);
    finished_.recv({}, partners[j], tag + 1);
  }
}

}  // namespace cl::compositor
