// bench/composite_scale: the compositor at a rank count, for simulated clusters (scripts/simulate,
// docs/scale.md) and for real runs alike. Each rank composites one RGBA16F + Z fragment (12 bytes
// a pixel) with the depth operator — dense; covering a square of 10 % of the frame at a place of
// its own; or, like volume rendering's subimages, covering the footprint of its kd-tree brick of
// a cube seen obliquely that fills the frame's height — by the strategies asked for, and rank 0
// prints one table row per case: the time (the slowest rank's, by MPI_Wtime: under SMPI the
// simulated clock), the bytes a rank sent (most and mean), the cost model's prediction with the
// α, β, γ given and its error (for images that are not dense, the model that follows the ranks'
// active rectangles: compositor/bounds_cost.hpp), and, with --check, whether the gathered
// composite equals the serial one bit for bit.
//
//   composite_scale [--megapixels M,M..] [--coverage C,C..|both] [--strategies S,S..]
//                   [--compress on|off|both] [--repetitions R] [--model ALPHA,BETA[,GAMMA]]
//                   [--torus DIMS...,CORES,LOOPBACK_BYTES_PER_S] (the link-sharing model too)
//                   [--small-messages BYTES_PER_S,BYTES] (the model's rate for messages under
//                   BYTES)
//                   [--fat-tree D1,D2..] (the model's fat tree: compositor.fat_tree)
//                   [--check] [--shared-buffers] [--speed-ratio R] [--label TEXT]
//                   [--json FILE] (each row also as a JSON line of FILE, for programs)
//                   [--model-ranks N] (the models alone for N ranks; --model with GAMMA wanted)
//                   [--rates] (instead: ranks 0 and 1's MPI rates, 64 KB to 64 MB messages)
//
// ENCODE: seconds a byte the encoder scans (the model with active bounds; γ if not given; in an
// approximating simulation the charged encoder's). The model's γ, unless given, is measured at
// start: rank 0 composites 32 MB behind 32 MB of its own memory (heap, never shared) three times,
// by the clock above (so under SMPI at the platform's speed). A strategy is direct-send,
// binary-swap, radix-k (the automatic factors), radix-k:AxBx.. or auto. A coverage is dense, sparse
// (the 10 % square) or bricks; both is dense,sparse.
// --shared-buffers: the run's buffers are SMPI shared allocations (one physical block for all
// simulated ranks): only rank 0 fills its fragment, and the compositing loops are sampled
// (mpi/simulation.hpp). Times hold, pixel values do not: --check is refused with it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench/measure.hpp"
#include "compositor/bounds_cost.hpp"
#include "compositor/strategy.hpp"
#include "compositor/torus_cost.hpp"
#include "core/errors.hpp"
#include "core/host_memory.hpp"
#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"
#include "mpi/simulation.hpp"

namespace {

using namespace cl;
using compositor::ChannelType;

enum class Coverage { kDense, kSparse, kBricks };

const char* coverageName(Coverage c) {
  return c == Coverage::kDense ? "dense" : (c == Coverage::kSparse ? "10 %" : "bricks");
}

struct Options {
  std::vector<double> megapixels{4};
  std::vector<Coverage> coverage{Coverage::kDense};
  std::vector<std::string> strategies{"direct-send", "binary-swap", "radix-k"};
  std::vector<bool> compress{true};
  int repetitions = 3;
  compositor::CostModel model;
  bool measureGamma = true;
  int modelRanks = 0;  // > 0: the models alone, for that many ranks (nothing composited)
  double speedRatio = 1.0;
  bool check = false;
  bool sharedBuffers = false;
  bool rates = false;
  std::string label = "-";
  std::string json;  // --json FILE: the table's rows as JSON lines too
};

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, by);)
    if (!part.empty()) out.push_back(part);
  return out;
}

double number(const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !(v > 0))
    throw InputError(std::string("composite_scale: ") + what + " wants positive numbers, not '" +
                     s + "'");
  return v;
}

std::vector<bool> choice(const std::string& v, const char* a, const char* b, const char* what) {
  if (v == a) return {false};
  if (v == b) return {true};
  if (v == "both") return {false, true};
  throw InputError(std::string("composite_scale: ") + what + " is " + a + ", " + b +
                   " or both, not '" + v + "'");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError("composite_scale: " + a + " wants a value");
      return argv[++i];
    };
    if (a == "--megapixels") {
      o.megapixels.clear();
      for (const std::string& m : split(value(), ',')) o.megapixels.push_back(number(m, a.c_str()));
    } else if (a == "--coverage") {
      o.coverage.clear();
      for (const std::string& c : split(value(), ',')) {
        if (c == "dense" || c == "both") o.coverage.push_back(Coverage::kDense);
        if (c == "sparse" || c == "both") o.coverage.push_back(Coverage::kSparse);
        if (c == "bricks") o.coverage.push_back(Coverage::kBricks);
        if (c != "dense" && c != "sparse" && c != "both" && c != "bricks")
          throw InputError("composite_scale: --coverage is dense, sparse, bricks or both, not '" +
                           c + "'");
      }
    } else if (a == "--strategies") {
      o.strategies = split(value(), ',');
    } else if (a == "--compress") {
      o.compress = choice(value(), "off", "on", "--compress");
    } else if (a == "--repetitions") {
      o.repetitions = static_cast<int>(number(value(), "--repetitions"));
    } else if (a == "--model") {
      const std::vector<std::string> p = split(value(), ',');
      if (p.size() < 2 || p.size() > 4)
        throw InputError("composite_scale: --model wants ALPHA,BETA[,GAMMA[,ENCODE]]");
      o.model.latency = number(p[0], "--model");
      o.model.bandwidth = number(p[1], "--model");
      o.measureGamma = p.size() == 2;
      if (!o.measureGamma) o.model.compute = number(p[2], "--model");
      if (p.size() == 4) o.model.encode = number(p[3], "--model");
    } else if (a == "--model-ranks") {
      o.modelRanks = static_cast<int>(number(value(), "--model-ranks"));
    } else if (a == "--check") {
      o.check = true;
    } else if (a == "--rates") {
      o.rates = true;
    } else if (a == "--shared-buffers") {
      o.sharedBuffers = true;
    } else if (a == "--speed-ratio") {
      o.speedRatio = number(value(), "--speed-ratio");
    } else if (a == "--label") {
      o.label = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--small-messages") {
      const std::vector<std::string> p = split(value(), ',');
      if (p.size() != 2)
        throw InputError("composite_scale: --small-messages wants BYTES_PER_S,BYTES");
      o.model.smallBandwidth = number(p[0], "--small-messages");
      o.model.smallMessage = number(p[1], "--small-messages");
    } else if (a == "--fat-tree") {
      o.model.fatTree.clear();
      for (const std::string& n : split(value(), ','))
        o.model.fatTree.push_back(static_cast<int>(number(n, "--fat-tree")));
    } else if (a == "--torus") {
      const std::vector<std::string> p = split(value(), ',');
      if (p.size() < 3) throw InputError("composite_scale: --torus wants DIMS...,CORES,LOOPBACK");
      o.model.torus.clear();
      for (std::size_t i = 0; i + 2 < p.size(); ++i)
        o.model.torus.push_back(static_cast<int>(number(p[i], "--torus")));
      o.model.ranksPerNode = static_cast<int>(number(p[p.size() - 2], "--torus"));
      o.model.loopbackBandwidth = number(p.back(), "--torus");
    } else {
      throw InputError("composite_scale: unknown argument " + a + " (see the file's header)");
    }
  }
  if (o.modelRanks > 0 && o.measureGamma)
    throw InputError("composite_scale: --model-ranks wants --model ALPHA,BETA,GAMMA[,ENCODE]");
  if (o.check && o.sharedBuffers)
    throw InputError(
        "composite_scale: --check compares pixels, which --shared-buffers does not keep");
  return o;
}

compositor::CompositeSettings settingsFor(const std::string& name, const Options& o,
                                          bool compress) {
  compositor::CompositeSettings s;
  s.compress = compress;
  s.sharedMemory = false;
  s.model = o.model;
  const std::size_t colon = name.find(':');
  s.strategy = compositor::kStrategies.parse(name.substr(0, colon));
  if (colon != std::string::npos)
    for (const std::string& k : split(name.substr(colon + 1), 'x'))
      s.radixFactors.push_back(static_cast<int>(number(k, "a radix factor")));
  return s;
}

const compositor::PixelLayout& layout() {
  static const compositor::PixelLayout l({{"R", ChannelType::kFloat16},
                                          {"G", ChannelType::kFloat16},
                                          {"B", ChannelType::kFloat16},
                                          {"A", ChannelType::kFloat16},
                                          {"Z", ChannelType::kFloat32}});
  return l;
}

// A well-mixed 32-bit hash of (a, b, c): the fragments are functions of rank and pixel, so rank 0
// can make every rank's fragment again for the serial composite.
std::uint32_t hash(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::uint32_t h =
      a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

float unit(std::uint32_t h) {
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// The square of 10 % of the frame that `rank` covers in a sparse case.
Region squareOf(int rank, int w, int h) {
  const int side = static_cast<int>(std::sqrt(0.1 * w * h));
  return {static_cast<int>(unit(hash(rank, 1, 0)) * (w - side)),
          static_cast<int>(unit(hash(rank, 2, 0)) * (h - side)), side, side};
}

// Rank `rank`'s brick of the unit cube split into `ranks` bricks as the renderer's kd-tree splits
// a uniform medium (decomp/kd_tree.hpp: ⌊n/2⌋ of n bricks to the left of a plane across the
// longest axis, the first on ties, at the left's share of the extent; bricks numbered left subtree
// first), seen by an orthographic camera turned 30° about the vertical and tilted 20° down, the
// whole cube's projection fitting the frame's height: the bounding rectangle of the brick's eight
// projected corners. Ranks of one subtree are neighbours in the cube, so their footprints overlap
// or touch, as a volume renderer's bricks do.
Region footprintOf(int rank, int ranks, int w, int h) {
  std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};
  for (int n = ranks, r = rank; n > 1;) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    const int left = n / 2;
    const double split = lo[axis] + (hi[axis] - lo[axis]) * left / n;
    if (r < left) {
      hi[axis] = split, n = left;
    } else {
      lo[axis] = split, r -= left, n -= left;
    }
  }
  const double yaw = 30.0 * M_PI / 180.0, pitch = 20.0 * M_PI / 180.0;
  auto project = [&](double x, double y, double z) {
    x -= 0.5, y -= 0.5, z -= 0.5;
    const double u = std::cos(yaw) * x + std::sin(yaw) * z;
    const double depth = -std::sin(yaw) * x + std::cos(yaw) * z;
    const double v = std::cos(pitch) * y - std::sin(pitch) * depth;
    return std::array<double, 2>{u, v};
  };
  auto box = [&](const std::array<double, 3>& l, const std::array<double, 3>& top, double& u0,
                 double& u1, double& v0, double& v1) {
    u0 = v0 = 1e30, u1 = v1 = -1e30;
    for (int c = 0; c < 8; ++c) {
      const auto [u, v] =
          project(c & 1 ? top[0] : l[0], c & 2 ? top[1] : l[1], c & 4 ? top[2] : l[2]);
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
  };
  double cu0, cu1, cv0, cv1, u0, u1, v0, v1;
  box({0, 0, 0}, {1, 1, 1}, cu0, cu1, cv0, cv1);
  box(lo, hi, u0, u1, v0, v1);
  const double scale = h / (cv1 - cv0);  // pixels a unit
  const double left = 0.5 * (w - scale * (cu1 - cu0));
  const int x0 = std::clamp(static_cast<int>(std::floor(left + (u0 - cu0) * scale)), 0, w);
  const int x1 = std::clamp(static_cast<int>(std::ceil(left + (u1 - cu0) * scale)), 0, w);
  const int y0 = std::clamp(static_cast<int>(std::floor((cv1 - v1) * scale)), 0, h);
  const int y1 = std::clamp(static_cast<int>(std::ceil((cv1 - v0) * scale)), 0, h);
  return {x0, y0, x1 - x0, y1 - y0};
}

Region coveredBy(int rank, int ranks, int w, int h, Coverage coverage) {
  switch (coverage) {
    case Coverage::kSparse:
      return squareOf(rank, w, h);
    case Coverage::kBricks:
      return footprintOf(rank, ranks, w, h);
    default:
      return {0, 0, w, h};
  }
}

// Rank `rank`'s fragment. `fill` false: storage only (shared buffers other ranks filled).
compositor::Fragment fragmentOf(int rank, int ranks, int w, int h, Coverage coverage, bool fill,
                                bool everywhere) {
  compositor::ByteBuffer storage(static_cast<std::size_t>(w) * h * layout().pixelBytes());
  compositor::Fragment f(w, h, layout(), std::move(storage));
  const Region covered = coveredBy(rank, ranks, w, h, coverage);
  if (fill) {
    compositor::fillIdentity(layout(), f.bytes().data(), f.pixelCount());
    const Region painted = everywhere ? Region{0, 0, w, h} : covered;
    for (int y = painted.y; y < painted.y + painted.height; ++y)
      for (int x = painted.x; x < painted.x + painted.width; ++x) {
        std::byte* p = f.pixel(x, y);
        const std::uint32_t r = hash(rank, x, y);
        for (int c = 0; c < 3; ++c) layout().set(p, c, unit(hash(r, c, 7)));
        layout().set(p, 3, 1.0f);
        layout().set(p, 4, 1.0f + 100.0f * unit(r));
      }
  }
  if (coverage != Coverage::kDense) f.setActiveBounds(covered);
  return f;
}

// The serial composite of every rank's fragment (rank order front to back), on rank 0.
compositor::Fragment serialComposite(int ranks, int w, int h, Coverage coverage) {
  compositor::Fragment acc = fragmentOf(0, ranks, w, h, coverage, true, false);
  for (int r = 1; r < ranks; ++r) {
    const compositor::Fragment back = fragmentOf(r, ranks, w, h, coverage, true, false);
    compositor::compositeBehind(compositor::Operator::kDepthNearest, layout(), acc.bytes().data(),
                                back.bytes().data(), acc.pixelCount());
  }
  return acc;
}

// Seconds a byte of the depth operator costs on this rank (the fastest of three runs over 32 MB).
double measureGamma() {
  const std::size_t pixels = (std::size_t{32} << 20) / layout().pixelBytes();
  std::vector<std::byte> acc(pixels * layout().pixelBytes()), back(acc.size());
  compositor::fillIdentity(layout(), acc.data(), pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    layout().set(back.data() + i * layout().pixelBytes(), 4, 1.0f + unit(hash(i, 3, 5)));
    layout().set(acc.data() + i * layout().pixelBytes(), 4, 1.0f + unit(hash(i, 4, 5)));
  }
  double best = 1e30;
  for (int r = 0; r < 3; ++r) {
    const double t0 = mpi::realSeconds();
    compositor::compositeBehind(compositor::Operator::kDepthNearest, layout(), acc.data(),
                                back.data(), pixels);
    best = std::min(best, mpi::realSeconds() - t0);
  }
  return best / static_cast<double>(acc.size());
}

struct Row {
  double ms = 0;
  double sentMax = 0, sentMean = 0;
  double receivedMax = 0;
  // The slowest rank's (last repetition): its rank, time in the exchanges, bytes taken in.
  int slowest = 0;
  double slowestExchangeMs = 0, slowestReceived = 0;
  std::string plan;
  int equal = -1;  // -1 not checked
};

Row runCase(const mpi::Communicator& world, const Options& o, const std::string& strategy,
            bool compress, double mp, Coverage coverage) {
  const int w = static_cast<int>(std::lround(std::sqrt(mp * 1e6 * 16.0 / 9.0)));
  const int h = static_cast<int>(std::lround(mp * 1e6 / w));
  const compositor::CompositeSettings settings = settingsFor(strategy, o, compress);
  const int N = world.size(), me = world.rank();
  // Shared buffers: one physical block for all, filled once by rank 0 everywhere (so every rank's
  // square holds pixels), and no copies; else each rank its own fragment, copied afresh each time
  // (composite() takes its fragment over).
  const compositor::Fragment mine = !o.sharedBuffers || me == 0
                                        ? fragmentOf(me, N, w, h, coverage, true, o.sharedBuffers)
                                        : fragmentOf(me, N, w, h, coverage, false, false);
  Row row;
  std::vector<double> ms;
  for (int r = 0; r < o.repetitions; ++r) {
    compositor::ByteBuffer storage;
    if (o.sharedBuffers)
      storage.resize(mine.bytes().size());
    else
      storage.assign(mine.bytes().begin(), mine.bytes().end());
    compositor::Fragment given(w, h, layout(), std::move(storage));
    given.setActiveBounds(mine.activeBounds());
    world.barrier();
    auto result = compositor::composite(world, std::move(given),
                                        compositor::Operator::kDepthNearest, {}, settings);
    ms.push_back(world.allreduce(result.stats.milliseconds, mpi::ReduceOp::kMax));
    const double sent = static_cast<double>(result.stats.bytesSent);
    row.sentMax = world.allreduce(sent, mpi::ReduceOp::kMax);
    row.sentMean = world.allreduce(sent, mpi::ReduceOp::kSum) / N;
    const double received = static_cast<double>(result.stats.bytesReceived);
    row.receivedMax = world.allreduce(received, mpi::ReduceOp::kMax);
    const double mine = result.stats.milliseconds;
    row.slowest = world.allreduce(mine == world.allreduce(mine, mpi::ReduceOp::kMax) ? me : N,
                                  mpi::ReduceOp::kMin);
    std::array<double, 2> slowest = {0.0, 0.0};
    if (me == row.slowest) slowest = {result.stats.exchangeMilliseconds, received};
    world.allreduce(std::span<double>(slowest), mpi::ReduceOp::kMax);
    row.slowestExchangeMs = slowest[0];
    row.slowestReceived = slowest[1];
    row.plan = result.stats.plan;
    if (o.check && r == 0) {
      const compositor::Fragment frame = compositor::gatherComposite(world, result, w, h, 0);
      int equal = 1;
      if (me == 0) {
        const compositor::Fragment serial = serialComposite(N, w, h, coverage);
        equal =
            std::memcmp(serial.bytes().data(), frame.bytes().data(), serial.bytes().size()) == 0;
      }
      row.equal = world.allreduce(equal, mpi::ReduceOp::kMin);
    }
  }
  row.ms = bench::median(ms);
  return row;
}

// --rates: what MPI moves between ranks 0 and 1 by message size, one way and both ways at once
// (a binary-swap round), by the clock above — real rates, or the platform's model of them (the
// calibration of its bandwidth factors by size, docs/scale.md).
void printRates(const mpi::Communicator& world, const std::string& label) {
  if (world.rank() == 0)
    std::printf(
        "| platform | message MB | one way ms | one way GB/s | both ways at once ms | each way "
        "GB/s |\n|---|---|---|---|---|---|\n");
  for (std::size_t bytes = std::size_t{1} << 16; bytes <= std::size_t{1} << 26; bytes *= 2) {
    const double one = bench::pointToPointSeconds(world, bytes);
    const double both = bench::exchangeSeconds(world, bytes);
    if (world.rank() == 0)
      std::printf("| %s | %.3f | %.4f | %.2f | %.4f | %.2f |\n", label.c_str(),
                  static_cast<double>(bytes) / 1e6, 1e3 * one,
                  static_cast<double>(bytes) / one / 1e9, 1e3 * both,
                  static_cast<double>(bytes) / both / 1e9);
  }
}

}  // namespace

int main(int argc, char** argv) {
  retainFreedMemory();
  mpi::Environment environment(argc, argv);
  const mpi::Communicator world = mpi::Communicator::world();
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const InputError& e) {
    if (world.rank() == 0) std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (o.rates) {
    if (world.size() < 2) {
      if (world.rank() == 0)
        std::fprintf(stderr, "composite_scale: --rates wants 2 ranks or more\n");
      return 2;
    }
    printRates(world, o.label);
    return 0;
  }
  if (o.sharedBuffers) mpi::setApproximation(true);
  if (o.measureGamma) {
    const double gamma = world.rank() == 0 ? measureGamma() / o.speedRatio : 0.0;
    o.model.compute = world.allreduce(gamma, mpi::ReduceOp::kMax);
  }
  const int N = o.modelRanks > 0 ? o.modelRanks : world.size();
  if (world.rank() == 0) {
    char small[96] = "";
    if (o.model.smallBandwidth > 0.0)
      std::snprintf(small, sizeof small, " (%.3g B/s under %.0f B)", o.model.smallBandwidth,
                    o.model.smallMessage);
    std::string tree;
    for (int d : o.model.fatTree) tree += (tree.empty() ? ", fat tree " : "x") + std::to_string(d);
    std::printf(
        "composite_scale: %d ranks%s%s, depth operator, RGBA16F + Z (12 B/pixel), median of %d; "
        "model alpha %.3g s, beta %.3g B/s%s, gamma %.3g s/B%s\n\n",
        N, mpi::simulated() ? " (simulated)" : "", o.modelRanks > 0 ? " (the models alone)" : "",
        o.repetitions, o.model.latency, o.model.bandwidth, small, o.model.compute, tree.c_str());
    std::printf(
        "| platform | ranks | MP | coverage | strategy | compress | ms | MB sent/rank max | "
        "MB sent/rank mean | model ms | model error | serial check |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  }
  struct TorusRow {
    double megapixels;
    Coverage coverage;
    std::string plan;
    double ms, model, torus;
  };
  std::vector<TorusRow> torusRows;
  std::FILE* json = nullptr;
  if (world.rank() == 0 && !o.json.empty()) {
    json = std::fopen(o.json.c_str(), "w");
    if (!json) {
      std::fprintf(stderr, "composite_scale: cannot write %s\n", o.json.c_str());
      return 3;
    }
  }
  for (double mp : o.megapixels)
    for (Coverage coverage : o.coverage)
      for (const std::string& strategy : o.strategies)
        for (bool compress : o.compress) {
          const int w = static_cast<int>(std::lround(std::sqrt(mp * 1e6 * 16.0 / 9.0)));
          const int h = static_cast<int>(std::lround(mp * 1e6 / w));
          const std::size_t bytes = static_cast<std::size_t>(w) * h * layout().pixelBytes();
          Row row;
          if (o.modelRanks == 0) row = runCase(world, o, strategy, compress, mp, coverage);
          if (world.rank() != 0) continue;
          // Every rank's rectangle and the plan the composite makes (`auto` on images that are
          // not dense plans by the active rectangles), on rank 0 alone: under SMPI every rank's
          // copy of N rectangles is memory of this one process (16 B × N² in all: 17 GB at 32 768
          // ranks).
          std::vector<Region> rects;
          for (int r = 0; r < N; ++r) rects.push_back(coveredBy(r, N, w, h, coverage));
          const compositor::CompositeSettings settings = settingsFor(strategy, o, compress);
          const compositor::Plan plan = coverage == Coverage::kDense
                                            ? compositor::planComposite(N, settings, bytes, h)
                                            : compositor::planForActiveBounds(
                                                  N, settings, w, h, layout().pixelBytes(), rects);
          if (o.modelRanks > 0) row.plan = compositor::describe(plan);
          // With charged kernels (a simulation that approximates), γ is what they were charged:
          // the mean of the depth kernels' measured costs, scaled to the simulated host (and the
          // encoder's, for the model with active bounds).
          compositor::CostModel cost = o.model;
          if (o.measureGamma) {
            double sum = 0.0;
            int n = 0;
            for (const auto& [kernel, seconds] : mpi::chargedKernels()) {
              const double perByte =
                  seconds / static_cast<double>(layout().pixelBytes()) / o.speedRatio;
              if (kernel.rfind("depth:", 0) == 0) sum += perByte, ++n;
              if (kernel.rfind("encode:", 0) == 0) cost.encode = perByte;
            }
            if (n > 0) cost.compute = sum / n;
          }
          // The plain model in the main table; on a torus (--torus: what `auto` planned with) the
          // model with link sharing in a second one.
          compositor::CostModel plain = cost;
          plain.torus.clear();
          // Dense without compression: the plain model; else the model that follows every rank's
          // active rectangle (and what the encoder does with it).
          double model = 0.0, torusModel = 0.0;
          if (coverage != Coverage::kDense || compress) {
            auto bounds = [&](const compositor::CostModel& m) {
              return compositor::boundsModelSeconds(plan, w, h, layout().pixelBytes(), rects,
                                                    compress, m) *
                     1e3;
            };
            model = bounds(plain);
            if (!cost.torus.empty()) torusModel = bounds(cost);
          } else {
            model = compositor::modelSeconds(plan, bytes, plain, h) * 1e3;
            if (!cost.torus.empty())
              torusModel = compositor::modelSeconds(plan, bytes, cost, h) * 1e3;
          }
          if (!cost.torus.empty())
            torusRows.push_back({mp, coverage, strategy == "auto" ? "auto: " + row.plan : row.plan,
                                 row.ms, model, torusModel});
          std::printf(
              "| %s | %d | %g | %s | %s | %s | %.3f | %.2f | %.2f | %.3f | %+.0f %% | %s |\n",
              o.label.c_str(), N, mp, coverageName(coverage),
              (strategy == "auto" ? "auto: " + row.plan : row.plan).c_str(),
              compress ? "on" : "off", row.ms, row.sentMax / 1e6, row.sentMean / 1e6, model,
              row.ms > 0 ? (model / row.ms - 1.0) * 100.0 : 0.0,
              row.equal < 0 ? "-" : (row.equal ? "equal" : "DIFFERS"));
          std::printf(
              "<!-- received: %.2f MB a rank at most; the slowest, rank %d: %.3f ms in the "
              "exchanges, %.2f MB received -->\n",
              row.receivedMax / 1e6, row.slowest, row.slowestExchangeMs, row.slowestReceived / 1e6);
          std::fflush(stdout);
          if (json) {
            // The same row for programs (the plan's name has no quote or backslash).
            std::fprintf(json,
                         "{\"platform\": \"%s\", \"ranks\": %d, \"megapixels\": %g, "
                         "\"coverage\": \"%s\", \"strategy\": \"%s\", \"plan\": \"%s\", "
                         "\"compress\": %s, \"ms\": %.6f, \"sent_max_bytes\": %.0f, "
                         "\"sent_mean_bytes\": %.1f, \"model_ms\": %.6f, \"check\": %s}\n",
                         o.label.c_str(), N, mp, coverageName(coverage), strategy.c_str(),
                         row.plan.c_str(), compress ? "true" : "false", row.ms, row.sentMax,
                         row.sentMean, model,
                         row.equal < 0 ? "null" : (row.equal ? "\"equal\"" : "\"differs\""));
            std::fflush(json);
          }
        }
  if (world.rank() == 0 && !o.model.torus.empty()) {
    std::printf(
        "\nthe model with link sharing on the torus (compositor/torus_cost.hpp):\n\n"
        "| platform | ranks | MP | coverage | strategy | ms | model ms | error | torus model ms | "
        "error |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (const TorusRow& r : torusRows)
      std::printf("| %s | %d | %g | %s | %s | %.3f | %.3f | %+.0f %% | %.3f | %+.0f %% |\n",
                  o.label.c_str(), N, r.megapixels, coverageName(r.coverage), r.plan.c_str(), r.ms,
                  r.model, r.ms > 0 ? (r.model / r.ms - 1.0) * 100.0 : 0.0, r.torus,
                  r.ms > 0 ? (r.torus / r.ms - 1.0) * 100.0 : 0.0);
  }
  if (json) std::fclose(json);
  if (world.rank() == 0)
    for (const auto& [kernel, seconds] : mpi::chargedKernels())
      std::printf("charged kernel %s: %.3g s/pixel, %.3g s/byte\n", kernel.c_str(), seconds,
                  seconds / static_cast<double>(layout().pixelBytes()));
  return 0;
}
