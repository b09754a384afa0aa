#include "node/passes/forward_pass.hpp"

#include <algorithm>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "node/gl/check.hpp"
#include "node/gl/loop_budget.hpp"

namespace cl {

namespace {

// forward.comp's counter words.
constexpr int kCounterWords = 14;
enum Counter {
  kOutgoing = 0,
  kOverflow = 1,
  kLaunched = 2,
  kEnded = 5,
  kLost = 8,
  kSuspended = 9,
  kDeposits = 10,
  kDeep = 11,
  kRecords = 12,
  kLoopLimit = 13
};
// Deposit records a dispatch at most: one an item.
constexpr int kRecordCapacity = ForwardPass::kCapacity / ForwardPass::kOutputLimit;

// forward.comp's FORWARD_WORK for each kind of incoming path: a kind-0 path steps and sends
// shadow rays (1 | 4), a camera segment (2) and a shadow ray (4) are traced alone, a camera path
// with its segment (kind 3) needs both (1 | 2 | 4); camera jobs take everything (15).
constexpr std::array<int, 4> kKindWork = {5, 2, 4, 7};

gl::Defines withWork(gl::Defines defines, int work) {
  defines.emplace_back("FORWARD_WORK", std::to_string(work));
  return defines;
}

std::uint32_t kindOf(const ForwardedPath& p) {
  return (p.words[10] >> 16) & 3u;
}

struct GpuNode {
  std::int32_t axis;
  float split;
  std::int32_t left, right;
};

}  // namespace

ForwardCounters& ForwardCounters::operator+=(const ForwardCounters& o) {
  for (int k = 0; k < kPathKinds; ++k) launched[k] += o.launched[k], ended[k] += o.ended[k];
  lost += o.lost, suspended += o.suspended, deposits += o.deposits, thirdBrick += o.thirdBrick;
  return *this;
}

ForwardPass::ForwardPass(const GpuVolume& volume, const decomp::KdTree& tree, int rank,
                         const Bounds& whole, int width, int height)
    : volume_(volume),
      program_(gl::Program::compute("volume/forward.comp", withWork(volume.defines(), 15))),
      nodes_(gl::Buffer::create()),
      outgoing_(gl::Buffer::create()),
      outgoingRank_(gl::Buffer::create()),
      deposits_(gl::Buffer::create()),
      counterBuffer_(gl::Buffer::create()),
      recordSums_(gl::Buffer::create()),
      recordPixels_(gl::Buffer::create()),
      loopBudget_(gl::loopBudget()),
      rank_(rank),
      ranks_(tree.brickCount()),
      width_(width),
      height_(height) {
  CL_CHECK(rank >= 0 && rank < ranks_);
  for (int work : kKindWork)
    kindPrograms_.push_back(
        gl::Program::compute("volume/forward.comp", withWork(volume.defines(), work)));
  std::vector<GpuNode> nodes;
  for (const decomp::KdTree::Node& n : tree.nodes())
    nodes.push_back(n.axis < 0 ? GpuNode{-1, 0.0f, n.brick, -1}
                               : GpuNode{n.axis, n.split, n.left, n.right});
  glNamedBufferStorage(nodes_.id(), static_cast<GLsizeiptr>(nodes.size() * sizeof(GpuNode)),
                       nodes.data(), 0);
  glNamedBufferStorage(outgoing_.id(), static_cast<GLsizeiptr>(kCapacity) * 48, nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(outgoingRank_.id(), static_cast<GLsizeiptr>(kCapacity) * 4, nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(deposits_.id(), static_cast<GLsizeiptr>(width) * height * 32, nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(counterBuffer_.id(), kCounterWords * 4, nullptr, GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(recordSums_.id(), static_cast<GLsizeiptr>(kRecordCapacity) * 16, nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(recordPixels_.id(), static_cast<GLsizeiptr>(kRecordCapacity) * 4, nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  // The next brick is looked up a thousandth of a voxel past a face (doubled while that is still
  // this brick): far above float rounding at the box's scale, far below any brick's size.
  const float extent = std::max({std::abs(whole.lo.x), std::abs(whole.lo.y), std::abs(whole.lo.z),
                                 std::abs(whole.hi.x), std::abs(whole.hi.y), std::abs(whole.hi.z)});
  const float nudge = std::max(1e-3f * volume.voxelSize(), 4e-7f * extent);
  wholeLo_ = glm::vec4(whole.lo, nudge);
  wholeHi_ = glm::vec4(whole.hi, 0.0f);
  clear();
  gl::checkGl("creating the forwarding pass");
}

void ForwardPass::clear(bool records) {
  recordMode_ = records;
  records_.clear();
  const std::uint32_t zero = 0;
  glClearNamedBufferData(deposits_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  glClearNamedBufferData(counterBuffer_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  counters_ = {};
}

int ForwardPass::cameraRows(int count) const {
  // Every sample of a row may leave its outputs.
  const std::uint64_t perRow = static_cast<std::uint64_t>(width_) * count * kOutputLimit;
  CL_CHECK_LE(perRow, static_cast<std::uint64_t>(kCapacity));
  return static_cast<int>(kCapacity / perRow);
}

void ForwardPass::traceCamera(const VolumeInputs& in, int first, int count, int y0, int rows,
                              PathsByRank& out) {
  CL_CHECK(rows >= 1 && rows <= cameraRows(count) && y0 >= 0 && y0 + rows <= height_);
  dispatch(program_, in,
           {0, static_cast<std::uint32_t>(y0), static_cast<std::uint32_t>(rows), first,
            std::min(count, kCameraSamplesPerInvocation), count},
           out);
}

void ForwardPass::traceIncoming(const VolumeInputs& in, std::span<const ForwardedPath> paths,
                                PathsByRank& out) {
  if (paths.empty()) return;
  if (paths.size() > incomingCapacity_) {
    // Grown to what arrives (a quarter more), never shrunk: reused by later rounds and frames.
    incomingCapacity_ = paths.size() + paths.size() / 4;
    incoming_ = gl::Buffer::create();
    glNamedBufferStorage(incoming_.id(), static_cast<GLsizeiptr>(incomingCapacity_ * 48), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
  }
  // By kind, then pixel: an invocation's lanes then run the same code on neighbouring rays (on
  // llvmpipe a divergent branch costs both sides; mixed kinds cost every kind's code).
  sorted_.assign(paths.begin(), paths.end());
  const auto key = [](const ForwardedPath& p) {
    return (static_cast<std::uint64_t>(kindOf(p)) << 32) | p.words[9];
  };
  std::stable_sort(sorted_.begin(), sorted_.end(),
                   [&](const ForwardedPath& a, const ForwardedPath& b) { return key(a) < key(b); });
  glNamedBufferSubData(incoming_.id(), 0, static_cast<GLsizeiptr>(sorted_.size() * 48),
                       sorted_.data());
  // Each kind's run of the queue by its own build of the kernel, in chunks whose outputs fit.
  const std::size_t chunk = kCapacity / kOutputLimit;
  for (std::size_t begin = 0; begin < sorted_.size();) {
    const std::uint32_t kind = kindOf(sorted_[begin]);
    std::size_t end = begin;
    while (end < sorted_.size() && kindOf(sorted_[end]) == kind) ++end;
    for (std::size_t i = begin; i < end; i += chunk) {
      const std::size_t n = std::min(chunk, end - i);
      dispatch(kindPrograms_[kind], in,
               {1, static_cast<std::uint32_t>(i),
                static_cast<std::uint32_t>((n + kPathsPerInvocation - 1) / kPathsPerInvocation),
                static_cast<int>(i + n), kPathsPerInvocation, 0},
               out);
    }
    begin = end;
  }
}

void ForwardPass::dispatch(const gl::Program& program, const VolumeInputs& in, const Job& job,
                           PathsByRank& out) {
  out.resize(static_cast<std::size_t>(ranks_));
  volume_.bind();
  program.use();
  glBindTextureUnit(0, in.viewDepth);
  glBindTextureUnit(3, in.shadowMap);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 11, nodes_.id());
  if (incoming_.id()) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 12, incoming_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 13, outgoing_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 14, outgoingRank_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 15, deposits_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 16, counterBuffer_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 17, recordSums_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 18, recordPixels_.id());
  glUniform4i(4, recordMode_ ? 1 : 0, kRecordCapacity, 0, 0);
  glUniform4i(0, job.kind, static_cast<GLint>(job.first), static_cast<GLint>(job.invocations),
              rank_);
  glUniform4i(1, job.limitX, kCapacity, kOutputLimit - 1, job.perInvocation);
  glUniform4fv(2, 1, &wholeLo_[0]);
  glUniform4fv(3, 1, &wholeHi_[0]);
  glUniform1i(5, job.batchSamples);
  gl::setLoopBudget(loopBudget_);
  if (job.kind == 0)
    glDispatchCompute(
        static_cast<GLuint>((width_ + 7) / 8), (job.invocations + 7) / 8,
        static_cast<GLuint>((job.batchSamples + job.perInvocation - 1) / job.perInvocation));
  else
    glDispatchCompute(1, (job.invocations + 63) / 64, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);

  std::uint32_t raw[kCounterWords];
  glGetNamedBufferSubData(counterBuffer_.id(), 0, sizeof(raw), raw);
  if (raw[kOverflow] != 0)
    throw InternalError("forwarding: " + std::to_string(raw[kOverflow]) +
                        " paths past the outgoing queue's capacity");
  if (raw[kLoopLimit] != 0)
    throw InternalError("forwarding: " + std::to_string(raw[kLoopLimit]) +
                        " invocations reached the driver's loop limit (a piece of tracing of more "
                        "than " +
                        std::to_string(gl::kLlvmpipeLoopLimit / 2) +
                        " loop iterations: shaders/common/loop_budget.glsl)");
  const std::uint32_t sent = raw[kOutgoing];
  if (sent > 0) {
    std::vector<ForwardedPath> paths(sent);
    std::vector<std::uint32_t> ranks(sent);
    glGetNamedBufferSubData(outgoing_.id(), 0, static_cast<GLsizeiptr>(sent) * 48, paths.data());
    glGetNamedBufferSubData(outgoingRank_.id(), 0, static_cast<GLsizeiptr>(sent) * 4, ranks.data());
    for (std::uint32_t i = 0; i < sent; ++i) {
      CL_CHECK_LT(ranks[i], static_cast<std::uint32_t>(ranks_));
      out[ranks[i]].push_back(paths[i]);
    }
  }
  if (const std::uint32_t n = raw[kRecords]; n > 0) {
    std::vector<float> sums(4 * static_cast<std::size_t>(n));
    std::vector<std::uint32_t> pixels(n);
    glGetNamedBufferSubData(recordSums_.id(), 0, static_cast<GLsizeiptr>(n) * 16, sums.data());
    glGetNamedBufferSubData(recordPixels_.id(), 0, static_cast<GLsizeiptr>(n) * 4, pixels.data());
    for (std::uint32_t i = 0; i < n; ++i)
      records_.push_back(
          {pixels[i], {sums[4 * i], sums[4 * i + 1], sums[4 * i + 2], sums[4 * i + 3]}});
  }
  for (int k = 0; k < kPathKinds; ++k) {
    counters_.launched[k] += raw[kLaunched + k];
    counters_.ended[k] += raw[kEnded + k];
  }
  counters_.lost += raw[kLost];
  counters_.suspended += raw[kSuspended];
  counters_.deposits += raw[kDeposits];
  counters_.thirdBrick += raw[kDeep];
  const std::uint32_t zero = 0;
  glClearNamedBufferData(counterBuffer_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  for (GLuint unit : {0u, 3u}) glBindTextureUnit(unit, 0);
  gl::checkGl("forwarding pass");
}

void ForwardPass::readDeposits(int samples, compositor::Fragment& out) const {
  CL_CHECK_EQ(out.width(), width_);
  CL_CHECK_EQ(out.height(), height_);
  CL_CHECK_EQ(out.layout().pixelBytes(), 16u);
  std::vector<std::uint32_t> raw(static_cast<std::size_t>(width_) * height_ * 8);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glGetNamedBufferSubData(deposits_.id(), 0, static_cast<GLsizeiptr>(raw.size() * 4), raw.data());
  gl::checkGl("reading the deposits");
  const double scale = 1.0 / (16777216.0 * samples);
  for (int y = 0; y < height_; ++y) {
    const std::size_t glRow = static_cast<std::size_t>(height_ - 1 - y) * width_;
    auto* px = reinterpret_cast<float*>(out.pixel(0, y));
    for (int x = 0; x < width_; ++x, px += 4) {
      const std::uint32_t* sums = &raw[8 * (glRow + static_cast<std::size_t>(x))];
      for (int c = 0; c < 4; ++c) {
        const auto v = static_cast<std::int64_t>(
            (static_cast<std::uint64_t>(sums[2 * c + 1]) << 32) | sums[2 * c]);
        px[c] = static_cast<float>(static_cast<double>(v) * scale);
      }
    }
  }
  out.fitActiveBoundsToNonZero();
}

}  // namespace cl
