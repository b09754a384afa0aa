#include "compositor/strategy.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <numeric>
#include <sstream>
#include <tuple>

#include "compositor/frame_memory.hpp"
#include "compositor/gather.hpp"
#include "compositor/run_length.hpp"
#include "core/check.hpp"
#include "mpi/requests.hpp"

namespace cl::compositor {

namespace {

constexpr int kTagBase = 5200;
// A piece is sent encoded only where its encoding takes at most this share of its raw bytes.
constexpr double kEncodedShare = 2.0 / 3.0;

// Rows [y0, y1) split k ways: part j.
std::pair<int, int> partRows(int y0, int y1, int k, int j) {
  const long n = y1 - y0;
  return {y0 + static_cast<int>(n * j / k), y0 + static_cast<int>(n * (j + 1) / k)};
}

std::vector<int> smallFactors(int n) {
  std::vector<int> primes;
  for (int p = 2; p * p <= n; ++p)
    while (n % p == 0) primes.push_back(p), n /= p;
  if (n > 1) primes.push_back(n);
  // Combine primes greedily into factors of at most 8, largest first.
  std::sort(primes.rbegin(), primes.rend());
  std::vector<int> out;
  for (int p : primes) {
    auto fit = std::find_if(out.begin(), out.end(), [&](int f) { return f * p <= 8; });
    if (fit != out.end())
      *fit *= p;
    else
      out.push_back(p);
  }
  if (out.empty()) out.push_back(1);
  return out;
}

std::string describe(const Plan& p) {
  std::ostringstream s;
  s << kStrategies.name(p.strategy);
  if (p.fold > 0) s << " fold " << p.fold << " +";
  s << ' ';
  for (std::size_t i = 0; i < p.factors.size(); ++i) s << (i ? "x" : "") << p.factors[i];
  return s.str();
}

// A band of rows of the frame held by this rank, as raw bytes (rows y0..y1, full width).
struct Band {
  int y0 = 0, y1 = 0;
  Region active;   // frame coordinates: outside it every pixel of the band is the identity
  ByteBuffer own;  // storage the band lives in (mine's, then reused pieces')
  std::byte* data = nullptr;  // rows y0..y1, inside `own`
};

Region boundingBox(const Region& a, const Region& b) {
  if (a.empty()) return b.empty() ? Region{0, 0, 0, 0} : b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width),
            y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

double modelSeconds(const Plan& plan, std::size_t bytes) {
  constexpr double alpha = 50e-6, beta = 5e9, gamma = 0.5e-9;
  double t = 0.0, b = static_cast<double>(bytes);
  if (plan.fold > 0) t += alpha + b / beta + b * gamma;
  for (int k : plan.factors) {
    if (k <= 1) continue;
    const double piece = b / k;
    t += (k - 1) * (alpha + piece / beta + piece * gamma);
    b = piece;
  }
  return t;
}

Plan planComposite(int ranks, const CompositeSettings& settings, std::size_t bytes) {
  CL_CHECK_GE(ranks, 1);
  auto directSend = [&] { return Plan{Strategy::kDirectSend, 0, {ranks}}; };
  auto binarySwap = [&] {
    int pow2 = 1;
    while (pow2 * 2 <= ranks) pow2 *= 2;
    Plan p{Strategy::kBinarySwap, ranks - pow2, {}};
    for (int n = pow2; n > 1; n /= 2) p.factors.push_back(2);
    if (p.factors.empty()) p.factors.push_back(1);
    return p;
  };
  auto radixK = [&] {
    Plan p{Strategy::kRadixK, 0,
           settings.radixFactors.empty() ? smallFactors(ranks) : settings.radixFactors};
    const long product =
        std::accumulate(p.factors.begin(), p.factors.end(), 1L, std::multiplies<>());
    for (int k : p.factors)
      if (k < 1) throw InputError("compositor.radix_factors: factors must be ≥ 1");
    if (product != ranks)
      throw InputError("compositor.radix_factors: the factors multiply to " +
                       std::to_string(product) + ", not the rank count " + std::to_string(ranks));
    return p;
  };
  switch (settings.strategy) {
    case Strategy::kDirectSend:
      return directSend();
    case Strategy::kBinarySwap:
      return binarySwap();
    case Strategy::kRadixK:
      return radixK();
    case Strategy::kAuto:
      break;
  }
  Plan best = binarySwap();
  for (const Plan& p : {directSend(), Plan{Strategy::kRadixK, 0, smallFactors(ranks)}})
    if (modelSeconds(p, bytes) < modelSeconds(best, bytes)) best = p;
  return best;
}

namespace {

// Over and sum round at every operation, and the strategies apply them in other groupings than a
// serial fold: on half channels those roundings would add up to several steps of half. Such
// fragments are composited in float and rounded to half once at the end, so the result is the
// exact composite within one rounding step. Depth only selects and stays in the given layout.
bool accumulatesInFloat(Operator op, const PixelLayout& layout) {
  if (op == Operator::kDepthNearest) return false;
  return std::any_of(layout.channels().begin(), layout.channels().end(),
                     [](const Channel& c) { return c.type == ChannelType::kFloat16; });
}

PixelLayout floatLayout(const PixelLayout& layout) {
  std::vector<std::string> names;
  for (const Channel& c : layout.channels()) names.push_back(c.name);
  return PixelLayout::floats(names);
}

Composited compositeInLayout(const mpi::Communicator& comm, Fragment mine, Operator op,
                             const std::vector<int>& order, const CompositeSettings& settings);

}  // namespace

Composited composite(const mpi::Communicator& comm, Fragment mine, Operator op,
                     const std::vector<int>& order, const CompositeSettings& settings) {
  if (!accumulatesInFloat(op, mine.layout()))
    return compositeInLayout(comm, std::move(mine), op, order, settings);
  const auto start = std::chrono::steady_clock::now();
  const PixelLayout given = mine.layout();
  Fragment wide = converted(mine, floatLayout(given));
  mine = Fragment();  // its memory free before compositing (room in the node's shared memory)
  Composited out = compositeInLayout(comm, std::move(wide), op, order, settings);
  out.pixels = converted(out.pixels, given);
  out.stats.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

Composited compositeInLayout(const mpi::Communicator& comm, Fragment mine, Operator op,
                             const std::vector<int>& order, const CompositeSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t sentBefore = comm.bytesSent();
  const PixelLayout layout = mine.layout();  // a copy: mine gives up its storage below
  checkLayoutFor(op, layout);
  const int P = comm.size(), W = mine.width(), H = mine.height();
  const std::size_t rowBytes = static_cast<std::size_t>(W) * layout.pixelBytes();

  // Virtual index = position in the front-to-back order.
  std::vector<int> rankAt(P);
  std::iota(rankAt.begin(), rankAt.end(), 0);
  if (!order.empty()) {
    CL_CHECK_EQ(static_cast<int>(order.size()), P);
    rankAt = order;
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < P; ++i) CL_CHECK_EQ(sorted[i], i);
  }
  const int v =
      static_cast<int>(std::find(rankAt.begin(), rankAt.end(), comm.rank()) - rankAt.begin());
  const Plan plan = planComposite(P, settings, mine.pixelCount() * layout.pixelBytes());

  // The band works in mine's storage from the start: no copy, and the empty parts stay untouched.
  Band band{0, H, mine.activeBounds(), {}, nullptr};
  std::size_t offset = 0;
  std::tie(band.own, offset) = std::move(mine).takeStorage();
  band.data = band.own.data() + offset;
  // Ranks whose fragments lie in the node's shared memory (FrameMemory on this communicator) read
  // the pieces of partners on their node in place: a header says where the rows are, the reader
  // composites straight from the partner's segment, and a message back says it is done with them.
  // Which ranks can is learnt up front (node per rank, −1: cannot), so both sides of a pair agree.
  auto* memory = dynamic_cast<FrameMemory*>(band.own.get_allocator().source);
  const bool shareable =
      memory != nullptr && memory->window().comm().congruent(comm) &&
      memory->offsetOf(band.data, static_cast<std::size_t>(H) * rowBytes).has_value();
  std::vector<std::int32_t> nodes(P, -1);
  if (shareable) nodes[comm.rank()] = memory->window().nodeOf(comm.rank());
  comm.allreduce(std::span<std::int32_t>(nodes), mpi::ReduceOp::kMax);
  auto inPlaceWith = [&](int rank) {
    return shareable && nodes[rank] == nodes[comm.rank()] && rank != comm.rank();
  };
  // Done-with-your-rows messages, both ways, completed before returning: no partner reads this
  // rank's memory once composite() is over.
  mpi::RequestSet finished(comm);
  std::uint64_t bytesRead = 0;
  // Encoded pieces, kept until their sends complete.
  std::vector<ByteBuffer> outgoing;
  // The rows' part of the band's active rectangle, in the rows' own coordinates.
  auto activeIn = [&](const Band& b, int r0, int r1) {
    const int top = std::max(r0, b.active.y), bottom = std::min(r1, b.active.y + b.active.height);
    if (b.active.empty() || bottom <= top) return Region{0, 0, 0, 0};
    return Region{b.active.x, top - r0, b.active.width, bottom - top};
  };
  // A piece on the wire: its rows as they are (raw), or their active-pixel encoding where that is
  // at most kEncodedShare of the raw bytes — past that, encoding (a copy of the active pixels on
  // the sender) costs more than the bytes it saves.
  struct Piece {
    std::span<const std::byte> bytes;
    bool raw = true;
  };
  auto payload = [&](const Band& b, int r0, int r1) -> Piece {
    const std::byte* first = b.data + static_cast<std::size_t>(r0 - b.y0) * rowBytes;
    const std::size_t bytes = static_cast<std::size_t>(r1 - r0) * rowBytes;
    if (!settings.compress) return {{first, bytes}, true};
    ByteBuffer encoded;
    if (!encodeActiveRowsWithin(layout, first, W, r1 - r0, activeIn(b, r0, r1),
                                static_cast<std::size_t>(bytes * kEncodedShare), encoded))
      return {{first, bytes}, true};
    outgoing.push_back(std::move(encoded));
    return {outgoing.back(), false};
  };
  // The active rectangles of the pieces the last exchange received, whether each came raw, and
  // whether it was read in place (from a node partner's memory); the buffers of those received.
  std::vector<Region> lastActive;
  std::vector<char> lastRaw, lastInPlace;
  // Whether piece j of an exchange goes with a header, and whether every piece of the last one did.
  auto withHeader = [&](std::size_t j) { return settings.compress || lastInPlace[j] != 0; };
  auto lastHeaders = [&] {
    for (std::size_t j = 0; j < lastInPlace.size(); ++j)
      if (!withHeader(j)) return false;
    return true;
  };
  std::vector<ByteBuffer> received;
  // Exchanges with `partners` (sendRows[j] to partner j, receive from partner j), each piece with
  // its header when compressed or read in place. Returns the pieces (in `received` or in the
  // partners' memory).
  auto exchange = [&](const std::vector<int>& partners,
                      const std::vector<std::pair<int, int>>& sendRows, std::size_t receiveBytes,
                      int tag) {
    struct Meta {
      std::uint64_t bytes, offset;
      std::int32_t x, y, width, height, raw, unused;
    };
    const std::size_t n = partners.size();
    lastInPlace.assign(n, 0);
    bool anyInPlace = false;
    for (std::size_t j = 0; j < n; ++j) anyInPlace |= (lastInPlace[j] = inPlaceWith(partners[j]));
    std::vector<Piece> sends;
    for (std::size_t j = 0; j < n; ++j) {
      const auto [r0, r1] = sendRows[j];
      sends.push_back(lastInPlace[j]
                          ? Piece{{band.data + static_cast<std::size_t>(r0 - band.y0) * rowBytes,
                                   static_cast<std::size_t>(r1 - r0) * rowBytes},
                                  true}
                          : payload(band, r0, r1));
    }
    // A header says a piece's size, form and active rectangle (frame coordinates) — so the
    // receiver can size its buffer and keep knowing where its band is empty — and, for a piece
    // read in place, where its rows are in the sender's segment. Compressed, headers and pieces
    // are posted together: the only wait before the pieces move is for the partners' headers,
    // which travel eagerly. Raw pieces over MPI go without one.
    std::vector<std::uint64_t> sizes(n, receiveBytes);
    lastActive.assign(n, Region{0, 0, W, H});
    lastRaw.assign(n, 1);
    std::vector<Meta> ours(n), theirs(n);
    // My rows are stored before any partner hears they are ready.
    if (anyInPlace) memory->window().sync();
    mpi::RequestSet outbound(comm);
    mpi::RequestSet headers(comm);
    bool anyHeader = false;
    for (std::size_t j = 0; j < n; ++j) {
      if (!withHeader(j)) continue;
      anyHeader = true;
      const auto [r0, r1] = sendRows[j];
      const Region a = activeIn(band, r0, r1);
      const std::uint64_t at =
          lastInPlace[j] ? *memory->offsetOf(sends[j].bytes.data(), sends[j].bytes.size()) : 0;
      ours[j] = {sends[j].bytes.size(), at, a.x, a.y + r0, a.width, a.height,
                 sends[j].raw ? 1 : 0,  0};
      outbound.send(std::as_bytes(std::span(&ours[j], 1)), partners[j], tag);
      if (!lastInPlace[j]) outbound.send(sends[j].bytes, partners[j], tag + 1);
      headers.recv(std::as_writable_bytes(std::span(&theirs[j], 1)), partners[j], tag);
    }
    if (anyHeader) headers.waitAll();
    if (anyInPlace) memory->window().sync();  // the partners' stores, now visible here
    for (std::size_t j = 0; j < n; ++j) {
      if (!withHeader(j)) continue;
      sizes[j] = theirs[j].bytes;
      lastActive[j] = {theirs[j].x, theirs[j].y, theirs[j].width, theirs[j].height};
      lastRaw[j] = theirs[j].raw != 0 ? 1 : 0;
    }
    received.assign(n, ByteBuffer());
    std::vector<std::span<const std::byte>> pieces(n);
    mpi::RequestSet data(comm);
    for (std::size_t j = 0; j < n; ++j) {
      if (lastInPlace[j]) {
        const std::span<const std::byte> segment = memory->window().of(partners[j]);
        CL_CHECK_LE(theirs[j].offset + sizes[j], segment.size());
        pieces[j] = segment.subspan(theirs[j].offset, sizes[j]);
        continue;
      }
      received[j].resize(sizes[j]);
      pieces[j] = received[j];
      data.recv(received[j], partners[j], tag + 1);
      // Raw: the receive posted before the send (sending first was 0–1.6 ms slower in 3 A/B runs).
      if (!settings.compress) outbound.send(sends[j].bytes, partners[j], tag + 1);
    }
    data.waitAll();
    outbound.waitAll();
    outgoing.clear();
    return pieces;
  };
  // After a round's compositing: tells the partners read in place that their rows are done with,
  // and hears the same of mine (completed at the end).
  auto doneReading = [&](const std::vector<int>& partners, int tag) {
    for (std::size_t j = 0; j < partners.size(); ++j) {
      if (!lastInPlace[j]) continue;
      finished.send({}, partners[j], tag + 1);
      finished.recv({}, partners[j], tag + 1);
    }
  };
  // Folds piece j, rows [r0, r1) of the frame, behind or in front of `acc` (the same rows).
  // A raw piece is composited only inside its active rectangle: outside it the piece is the
  // identity, as the encoded form skips it.
  auto foldPiece = [&](bool inFront, std::byte* acc, int r0, int r1,
                       std::span<const std::byte> piece, std::size_t j) {
    const std::size_t pixels = static_cast<std::size_t>(r1 - r0) * W;
    if (!lastRaw[j]) {
      if (inFront)
        compositeEncodedInFront(op, layout, acc, pixels, piece);
      else
        compositeEncodedBehind(op, layout, acc, pixels, piece);
      return;
    }
    const Region& a = lastActive[j];
    const int top = std::max(r0, a.y), bottom = std::min(r1, a.y + a.height);
    if (a.empty() || bottom <= top) return;
    auto apply = [&](std::size_t at, std::size_t count) {
      if (lastInPlace[j]) bytesRead += count * layout.pixelBytes();
      if (inFront)
        compositeInFront(op, layout, acc + at, piece.data() + at, count);
      else
        compositeBehind(op, layout, acc + at, piece.data() + at, count);
    };
    if (a.x == 0 && a.width == W) {
      apply(static_cast<std::size_t>(top - r0) * rowBytes,
            static_cast<std::size_t>(bottom - top) * W);
      return;
    }
    for (int y = top; y < bottom; ++y)
      apply(static_cast<std::size_t>(y - r0) * rowBytes +
                static_cast<std::size_t>(a.x) * layout.pixelBytes(),
            static_cast<std::size_t>(a.width));
  };

  int tag = kTagBase;
  int w = v;  // index among the ranks that take part in the rounds
  bool active = true;
  // Fold: of each pair (2i, 2i+1) with 2i+1 < 2·fold, the back one hands its whole image forward.
  if (plan.fold > 0) {
    if (v < 2 * plan.fold) {
      if (v % 2 == 1) {
        (void)exchange({rankAt[v - 1]}, {{0, H}}, 0, tag);  // sends, receives nothing
        doneReading({rankAt[v - 1]}, tag);
        active = false;
      } else {
        auto got = exchange({rankAt[v + 1]}, {{0, 0}}, static_cast<std::size_t>(H) * rowBytes, tag);
        foldPiece(false, band.data, 0, H, got[0], 0);
        doneReading({rankAt[v + 1]}, tag);
        band.active = lastHeaders() ? boundingBox(band.active, lastActive[0]) : Region{0, 0, W, H};
        w = v / 2;
      }
    } else {
      w = v - plan.fold;
    }
    tag += 2;
  }
  // Map from round index to rank for the survivors.
  std::vector<int> rankOfW;
  for (int u = 0; u < P; ++u)
    if (u >= 2 * plan.fold || u % 2 == 0) rankOfW.push_back(rankAt[u]);

  if (active) {
    int stride = 1;
    for (int k : plan.factors) {
      if (k > 1) {
        const int digit = (w / stride) % k;
        std::vector<int> partners;
        std::vector<int> digits;
        std::vector<std::pair<int, int>> sendRows;
        for (int j = 0; j < k; ++j) {
          if (j == digit) continue;
          partners.push_back(rankOfW[w + (j - digit) * stride]);
          digits.push_back(j);
          sendRows.push_back(partRows(band.y0, band.y1, k, j));
        }
        const auto [m0, m1] = partRows(band.y0, band.y1, k, digit);
        const auto got =
            exchange(partners, sendRows, static_cast<std::size_t>(m1 - m0) * rowBytes, tag);
        // Fold the k contributions of my piece in front-to-back (digit) order, into storage
        // that can be reused: my own band (in place) when I am in front, else the front piece.
        std::byte* myRows = band.data + static_cast<std::size_t>(m0 - band.y0) * rowBytes;
        Band next{m0, m1, {0, m0, W, m1 - m0}, {}, nullptr};
        std::byte* acc = nullptr;
        int at = digit;  // the contribution whose storage holds the result
        // (A band in shared memory stays there: partners may read it in place next round.)
        if (digit == 0 || !lastRaw[0] || lastInPlace[0] || shareable) {
          acc = myRows;  // in place, inside the band's storage
          next.own = std::move(band.own);
        } else {
          // The front piece came raw: fold into it as received (no copy of mine).
          at = 0;
          next.own = std::move(received[0]);
          acc = next.own.data();
        }
        // got[] and lastRaw[] hold the contributions of every digit but mine, in digit order.
        auto index = [&](int j) { return static_cast<std::size_t>(j < digit ? j : j - 1); };
        // Behind the result's own piece, in order; then in front of it, nearest last — rows
        // [b0, b1) of every contribution at a time.
        auto foldRows = [&](int b0, int b1) {
          const std::size_t skip = static_cast<std::size_t>(b0 - m0) * rowBytes;
          const std::size_t count = static_cast<std::size_t>(b1 - b0) * W;
          for (int j = at + 1; j < k; ++j) {
            if (j == digit)
              compositeBehind(op, layout, acc + skip, myRows + skip, count);
            else
              foldPiece(false, acc + skip, b0, b1, got[index(j)].subspan(skip), index(j));
          }
          for (int j = at - 1; j >= 0; --j) {
            if (j == digit)
              compositeInFront(op, layout, acc + skip, myRows + skip, count);
            else
              foldPiece(true, acc + skip, b0, b1, got[index(j)].subspan(skip), index(j));
          }
        };
        // With three or more contributions of raw rows, in blocks of about 256 KB that stay in
        // cache from one contribution to the next (the result is read and written once per
        // block, not once per contribution); encoded pieces are folded whole.
        const bool allRaw = std::all_of(lastRaw.begin(), lastRaw.end(), [](char c) { return c; });
        const int blockRows =
            k > 2 && allRaw ? std::max(1, static_cast<int>((std::size_t{256} << 10) /
                                                           std::max<std::size_t>(rowBytes, 1)))
                            : std::max(m1 - m0, 1);
        for (int b0 = m0; b0 < m1; b0 += blockRows) foldRows(b0, std::min(m1, b0 + blockRows));
        doneReading(partners, tag);
        // The band's active rectangle: the bounding box of every contribution's.
        Region box = activeIn(band, m0, m1);
        if (!box.empty()) box.y += m0;
        for (const Region& r : lastActive) box = boundingBox(box, r);
        next.active = lastHeaders() ? box : Region{0, m0, W, m1 - m0};
        next.data = acc;
        band = std::move(next);
      }
      stride *= k;
      tag += 2;
    }
  }

  // Nobody reads this rank's memory past here.
  finished.waitAll();
  Composited out;
  if (active) {
    const int rows = band.y1 - band.y0;
    out.owned = {0, band.y0, W, rows};
    // The band may sit inside older storage: keep it there and say where.
    const auto at = static_cast<std::size_t>(band.data - band.own.data());
    out.pixels = Fragment(W, rows, layout, std::move(band.own), at);
  } else {
    out.owned = {0, 0, W, 0};
    out.pixels = Fragment(W, 0, layout);
  }
  out.stats.plan = describe(plan);
  out.stats.bytesSent = comm.bytesSent() - sentBefore;
  out.stats.bytesReadInPlace = bytesRead;
  out.stats.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

Fragment gatherComposite(const mpi::Communicator& comm, const Composited& part, int width,
                         int height, int root) {
  const PixelLayout& layout = part.pixels.layout();
  Fragment frame = comm.rank() == root ? Fragment(width, height, layout) : Fragment();
  gatherRows(comm, part.pixels.bytes().data(), part.owned, layout.pixelBytes(),
             comm.rank() == root ? frame.bytes().data() : nullptr, width, height, root);
  return frame;
}

}  // namespace cl::compositor
