#pragma once
// How the pieces of a compositing round move between ranks (compositor/strategy.cpp holds the
// rounds): by MPI messages — raw rows, or their active-pixel encoding with a header — or, between
// ranks whose fragments lie in one node's shared memory (compositor/frame_memory.hpp), read in
// place: a header says where the rows are in the sender's segment, the reader composites straight
// from it, and a message back says it is done with them.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "compositor/active_mask.hpp"
#include "compositor/byte_buffer.hpp"
#include "compositor/frame_memory.hpp"
#include "compositor/pixel_layout.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"
#include "mpi/requests.hpp"

namespace cl::compositor {

// Rows [y0, y1) of the frame (full width) held by this rank, as raw bytes.
struct Band {
  int y0 = 0, y1 = 0;
  Region active;   // frame coordinates: outside it every pixel of the band is the identity
  ByteBuffer own;  // storage the band lives in (the fragment's, then reused pieces')
  std::byte* data = nullptr;  // rows y0..y1, inside `own`
  // In a simulation that approximates only: which of the band's pixels are active (its pixels
  // hold nothing there; compositor/active_mask.hpp).
  ActiveMask mask;
};

// The part of the band's active rectangle within frame rows [r0, r1), in the rows' coordinates.
[[nodiscard]] Region activeIn(const Band& band, int r0, int r1);

// The wire header that goes before a piece (compressed, or read in place): its size and form and
// its active rectangle in frame coordinates — so the receiver can size its buffer and keep knowing
// where its band is empty — and, for a piece read in place, where its rows start in the sender's
// segment of the node's window.
struct PieceHeader {
  std::uint64_t bytes = 0;
  std::uint64_t offset = 0;
  std::int32_t x = 0, y = 0, width = 0, height = 0;
  std::int32_t raw = 1;
  // In a simulation that approximates: a raw piece's first bytes hold its run table (its pixels
  // hold nothing; compositor/active_mask.hpp). Always 0 elsewhere.
  std::int32_t runTable = 0;
};
static_assert(sizeof(PieceHeader) == 40, "PieceHeader travels as bytes");

// One partner's piece of an exchange.
struct ReceivedPiece {
  std::span<const std::byte> bytes;  // in a receive buffer, or in the partner's segment
  Region active;                     // frame coordinates (the whole frame without a header)
  bool raw = true;                   // raw rows, else the active-pixel encoding
  bool inPlace = false;              // read from the partner's memory on this node
  bool withHeader = false;           // came with a header (its active rectangle is known)
  bool runTable = false;             // raw, and its first bytes hold its run table (see above)
};

class Transport {
 public:
  // Whether `band` (this rank's whole frame, `rowBytes` a row) lies in a FrameMemory on a
  // communicator congruent with `comm`: partners on its node may read it in place.
  [[nodiscard]] static bool shareable(const mpi::Communicator& comm, const Band& band,
                                      std::size_t rowBytes);
  // `shareable`: shareable() of this rank's band; `anyShareable`: its maximum over the ranks,
  // which the caller has all-reduced. Collective over `comm` where `anyShareable`: every rank
  // learns which ranks hold their band in shared memory, and on which node, so both sides of a pair
  // agree on the path. `band` is this rank's whole frame (`width` × `height`) at the start.
  Transport(const mpi::Communicator& comm, const PixelLayout& layout, int width, int height,
            const Band& band, bool compress, bool shareable, bool anyShareable);

  // Sends frame rows sendRows[j] of `band` to partners[j] and receives one piece from each
  // (`receiveBytes` of raw rows, or what its header says), with tags `tag` and `tag` + 1.
  // The pieces stay valid until the next exchange. `self`: where the partners are the other
  // members of a group, in order, this rank's place in it — past kExchangeWindow partners the
  // headers then go in batches of the pairwise schedule (schedule()) and the pieces in its order
  // through a sliding window of kExchangeWindow receives and as many sends; −1: all at once.
  [[nodiscard]] std::vector<ReceivedPiece> exchange(
      const Band& band, const std::vector<int>& partners,
      const std::vector<std::pair<int, int>>& sendRows, std::size_t receiveBytes, int tag,
      int self = -1);

  // At most this many partners' messages in flight at once in a group's exchange.
  static constexpr std::size_t kExchangeWindow = 8;
  // One step of an exchange: the partner (index) sent to and the one received from.
  struct Step {
    std::size_t to, from;
  };
  // The steps of an exchange with n partners, this rank at place `self` (−1: none) of the group
  // of n + 1, in batches: one batch of every partner, step j with partner j both ways, where
  // n ≤ kExchangeWindow or self < 0; else the pairwise schedule — at step s = 1 … n, send to the
  // member s places after this one and receive from the one s places before (cyclically), so that
  // every rank sends one piece and receives one a step — kExchangeWindow steps a batch.
  [[nodiscard]] static std::vector<std::vector<Step>> schedule(std::size_t n, int self);
  // The buffer piece j of the last exchange was received into (its storage reused by a band).
  [[nodiscard]] ByteBuffer takeReceived(std::size_t j) { return std::move(received_[j]); }
  // After a round's compositing: tells the partners read in place that their rows are done with,
  // and hears the same of this rank's (completed by finish()).
  void doneReading(const std::vector<int>& partners, const std::vector<ReceivedPiece>& pieces,
                   int tag);
  // Waits until no partner reads this rank's memory any more.
  void finish() { finished_.waitAll(); }

  // This rank's band lies in the node's shared memory, readable by its node partners.
  [[nodiscard]] bool shareable() const { return shareable_; }

 private:
  struct Outgoing {
    std::span<const std::byte> bytes;
    bool raw = true;
    bool runTable = false;  // PieceHeader::runTable
  };
  [[nodiscard]] bool inPlaceWith(int rank) const;
  [[nodiscard]] Outgoing payload(const Band& band, int r0, int r1);
  [[nodiscard]] Outgoing approximatedPayload(const Band& band, int r0, int r1, const Region& active,
                                             std::size_t limit);

  const mpi::Communicator& comm_;
  const PixelLayout& layout_;
  int width_, height_;
  std::size_t rowBytes_;
  bool compress_;
  FrameMemory* memory_ = nullptr;
  bool shareable_ = false;
  std::vector<std::int32_t> nodes_;   // node of each rank, −1: its band cannot be read in place
                                      // (empty where no rank's band is shareable)
  mpi::RequestSet finished_;          // done-with-your-rows messages, both ways
  std::vector<ByteBuffer> outgoing_;  // encoded pieces, kept until their sends complete
  std::vector<ByteBuffer> received_;  // the last exchange's receive buffers
};

}  // namespace cl::compositor
