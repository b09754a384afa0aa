#pragma once
// Brick mode's multiple scattering on the GPU by path forwarding (shaders/volume/forward.comp):
// wavefront jobs over this rank's brick — the camera paths of a batch of samples, or a queue of
// paths received from other ranks — whose paths that leave the brick come back grouped by the
// rank that owns where they go; contributions are deposited on this rank into a frame-sized
// 64-bit fixed-point accumulation. Buffers are made once and reused across jobs, rounds and
// frames; only outgoing paths are read back, only incoming ones uploaded.
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "compositor/fragment.hpp"
#include "decomp/kd_tree.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/gpu/gpu_volume.hpp"
#include "node/passes/volume_pass.hpp"
#include "node/scene/scene.hpp"

namespace cl {

// A path in flight: position, remaining length, direction (octahedral), weight, pixel, sample,
// kind, bounce and random-stream counter in 48 bytes (forward.comp, packPath).
struct ForwardedPath {
  std::array<std::uint32_t, 12> words;
};
static_assert(sizeof(ForwardedPath) == 48);

// A deposit sent to its pixel's owner: an item's sum (L.rgb, 1 − T) at a pixel (GL rows).
struct DepositRecord {
  std::uint32_t pixel;
  std::array<float, 4> sum;
};
static_assert(sizeof(DepositRecord) == 20);

// Outgoing paths by destination rank (a rank's own entry: paths suspended to its next round).
using PathsByRank = std::vector<std::vector<ForwardedPath>>;

// Path kinds: the camera's (or a scattered) path, the camera segment's transmittance, a shadow ray
// (counted apart; a record of forward.comp's kind 3 carries a camera path with its segment).
inline constexpr int kPathKinds = 3;

struct ForwardCounters {
  std::array<std::uint64_t, kPathKinds> launched{}, ended{};
  std::uint64_t lost = 0;        // left a brick where no other brick was found (0 expected)
  std::uint64_t suspended = 0;   // held to this rank's next round (an item's output limit)
  std::uint64_t deposits = 0;    // contributions added to the accumulation
  std::uint64_t thirdBrick = 0;  // arrivals of paths in their third brick or later

  ForwardCounters& operator+=(const ForwardCounters& o);
};

class ForwardPass {
 public:
  // Needs a current GL context; `volume` (its block, this rank's brick of `tree`) outlives it.
  ForwardPass(const GpuVolume& volume, const decomp::KdTree& tree, int rank, const Bounds& whole,
              int width, int height);

  // Zeroes the accumulation and the counters (a frame's start). With `records`, the jobs' deposits
  // come back as records (takeRecords) instead of being accumulated.
  void clear(bool records = false);
  // The deposit records of the jobs since the last call.
  [[nodiscard]] std::vector<DepositRecord> takeRecords() { return std::exchange(records_, {}); }
  // Rows of pixels one camera job traces at `count` samples a pixel: every item's outputs fit
  // the outgoing queue.
  [[nodiscard]] int cameraRows(int count) const;
  // Camera samples [first, first + count) of every pixel of rows [y0, y0 + rows) (GL rows, at most
  // cameraRows(count) of them) whose ray enters the volume in this brick, clipped at
  // `in.viewDepth`; paths that leave the brick are appended to `out`.
  void traceCamera(const VolumeInputs& in, int first, int count, int y0, int rows,
                   PathsByRank& out);
  // The paths in `paths`, received from other ranks (or suspended here).
  void traceIncoming(const VolumeInputs& in, std::span<const ForwardedPath> paths,
                     PathsByRank& out);
  // The accumulation as premultiplied means over `samples` into `out` (the frame's size, four
  // floats a pixel: L.rgb, 1 − T — their sum over the ranks is the pixel's estimate), with its
  // active bounds.
  void readDeposits(int samples, compositor::Fragment& out) const;
  [[nodiscard]] const ForwardCounters& counters() const { return counters_; }

  // Outputs of one item at most (a path is suspended past limit − 1) and the outgoing queue's
  // capacity: a job is dispatched in chunks of capacity / limit items.
  static constexpr int kOutputLimit = 4;
  static constexpr int kCapacity = 1 << 20;
  // Incoming paths an invocation traces (its counts and deposits added once), and camera samples
  // of one pixel: an invocation's counts and deposits cost a few atomics, which llvmpipe
  // serialises, so an invocation takes many (the loop budget stops a long one).
  static constexpr int kPathsPerInvocation = 16;
  static constexpr int kCameraSamplesPerInvocation = 32;

 private:
  // One dispatch: `invocations` invocations (camera: rows of pixels, each pixel's batch of
  // `batchSamples` over invocations of `perInvocation` samples) of job `kind` (0 camera,
  // 1 incoming) from row or path `first`; limitX: the batch's first sample, or the incoming
  // chunk's end.
  struct Job {
    int kind;
    std::uint32_t first, invocations;
    int limitX, perInvocation, batchSamples;
  };
  void dispatch(const gl::Program& program, const VolumeInputs& in, const Job& job,
                PathsByRank& out);

  const GpuVolume& volume_;
  // The kernel with all its code (camera jobs), and built for each kind of incoming path (index:
  // the kind in forward.comp, 0–3) with only the code that kind needs.
  gl::Program program_;
  std::vector<gl::Program> kindPrograms_;
  gl::Buffer nodes_, incoming_, outgoing_, outgoingRank_, deposits_, counterBuffer_;
  gl::Buffer recordSums_, recordPixels_;
  bool recordMode_ = false;
  std::vector<DepositRecord> records_;
  std::size_t incomingCapacity_ = 0;
  std::vector<ForwardedPath> sorted_;  // the incoming queue as uploaded
  int loopBudget_;                     // gl::loopBudget() of the context
  int rank_, ranks_, width_, height_;
  glm::vec4 wholeLo_, wholeHi_;
  ForwardCounters counters_;
};

}  // namespace cl
