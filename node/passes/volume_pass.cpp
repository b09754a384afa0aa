#include "node/passes/volume_pass.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "node/gl/check.hpp"
#include "node/gl/loop_budget.hpp"

namespace cl {
namespace {

// The most samples a dispatch traces (MAX_BATCH: shaders/volume/volume.comp's loop guard).
constexpr int kMaxBatch = 64;

gl::Defines traceDefines(gl::Defines defines) {
  defines.emplace_back("MAX_BATCH", std::to_string(kMaxBatch));
  return defines;
}

}  // namespace

VolumePass::VolumePass(const VolumeSettings& settings, const VolumeData& data,
                       const glm::vec3& sunDirection)
    : volume_(settings, data, sunDirection),
      trace_(gl::Program::compute("volume/volume.comp", traceDefines(volume_.defines()))),
      lightMap_(gl::Program::compute("volume/light_map.comp", volume_.defines())),
      share_(gl::makeTexture3D(settings.lightMapSize, settings.lightMapSize,
                               settings.lightMapSlices, GL_LINEAR)),
      pendingCounts_(gl::Buffer::create()),
      loopBudget_(gl::loopBudget()),
      mapSize_(settings.lightMapSize),
      mapSlices_(settings.lightMapSlices) {
  const std::uint32_t zero[2] = {0, 0};
  glNamedBufferStorage(pendingCounts_.id(), sizeof(zero), zero, GL_DYNAMIC_STORAGE_BIT);
  gl::checkGl("creating the volume pass");
}

void VolumePass::computeLightShare() {
  volume_.bind();
  lightMap_.use();
  glUniformMatrix4fv(0, 1, GL_FALSE, &volume_.mapToWorld()[0][0]);
  // Substeps per slice: even, each at most half a voxel.
  const float sliceDepth = volume_.lightDepth() / static_cast<float>(mapSlices_);
  const int substeps =
      2 * std::max(1, static_cast<int>(std::ceil(sliceDepth / volume_.voxelSize())));
  glUniform1i(1, substeps);
  glBindImageTexture(0, share_.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_R32F);
  glDispatchCompute(static_cast<GLuint>((mapSize_ + 7) / 8),
                    static_cast<GLuint>((mapSize_ + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                  GL_TEXTURE_UPDATE_BARRIER_BIT);
  gl::checkGl("volume light map");
}

std::vector<float> VolumePass::readLightShare() const {
  std::vector<float> out(static_cast<std::size_t>(mapSize_) * mapSize_ * mapSlices_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(share_.id(), 0, GL_RED, GL_FLOAT, static_cast<GLsizei>(out.size() * 4),
                    out.data());
  gl::checkGl("reading the light map");
  return out;
}

void VolumePass::setLightTotal(std::span<const float> total) {
  if (!total_.id()) total_ = gl::makeTexture3D(mapSize_, mapSize_, mapSlices_, GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(total_.id(), 0, 0, 0, 0, mapSize_, mapSize_, mapSlices_, GL_RED, GL_FLOAT,
                      total.data());
  gl::checkGl("uploading the light map");
}

void VolumePass::render(const VolumeInputs& in, const Region& glRegion,
                        const VolumeProgress& progress) {
  trace(in, glRegion.width, glRegion.height, progress, [&] {
    glUniform4i(1, 0, 0, 0, 0);
    trace_.dispatchOver(glRegion);
  });
}

void VolumePass::renderBlocks(const VolumeInputs& in, const decomp::BlockInterleave& plan, int rank,
                              const VolumeProgress& progress) {
  CL_CHECK_EQ(plan.size(), 8);  // one work group a block
  const int count = plan.count(rank);
  const int width = plan.compactWidth(), height = plan.compactHeight(rank);
  trace(in, width, height, progress, [&] {
    glUniform4i(1, plan.columns(), plan.ranks(), rank, count);
    glDispatchCompute(static_cast<GLuint>(plan.columns()),
                      static_cast<GLuint>((count + plan.columns() - 1) / plan.columns()), 1);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_PIXEL_BUFFER_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
  });
}

VolumeCounters VolumePass::counters() const {
  VolumeCounters c = volume_.readCounters();
  c.resumed = resumed_;
  return c;
}

void VolumePass::resizeAccumulation(int width, int height) {
  if (width == accumWidth_ && height == accumHeight_) return;
  accum_ = gl::makeTexture2D(GL_RGBA32F, std::max(width, 1), std::max(height, 1));
  accumWidth_ = width;
  accumHeight_ = height;
  // A pixel's progress (4 × 16 bytes) and two lists of pending pixels, where a batch may not fit
  // the loop budget (on a GPU it always does: one element each).
  const bool bounded = loopBudget_ < std::numeric_limits<int>::max();
  const GLsizeiptr pixels =
      bounded ? static_cast<GLsizeiptr>(std::max(width, 1)) * std::max(height, 1) : 1;
  for (gl::Buffer* b : {&pendingState_, &pending_[0], &pending_[1]}) *b = gl::Buffer::create();
  glNamedBufferStorage(pendingState_.id(), pixels * 64, nullptr, 0);
  for (gl::Buffer& b : pending_) glNamedBufferStorage(b.id(), pixels * 4, nullptr, 0);
}

int VolumePass::takePending() {
  std::uint32_t counts[2] = {0, 0};
  glGetNamedBufferSubData(pendingCounts_.id(), 0, sizeof(counts), counts);
  if (counts[1] != 0)
    throw InternalError("volume pass: " + std::to_string(counts[1]) +
                        " invocations reached the driver's loop limit of " +
                        std::to_string(gl::kLlvmpipeLoopLimit) +
                        " iterations (a piece of tracing longer than loop_budget.glsl's margin)");
  const std::uint32_t zero[2] = {0, 0};
  glNamedBufferSubData(pendingCounts_.id(), 0, sizeof(zero), zero);
  return static_cast<int>(counts[0]);
}

void VolumePass::trace(const VolumeInputs& in, int width, int height,
                       const VolumeProgress& progress, const std::function<void()>& dispatch) {
  resizeAccumulation(width, height);
  volume_.clearCounters();
  resumed_ = 0;
  if (width <= 0 || height <= 0) return;
  volume_.bind();
  glBindTextureUnit(0, in.viewDepth);
  glBindTextureUnit(3, in.shadowMap);
  glBindTextureUnit(8, lightTotal());
  glBindTextureUnit(9, share_.id());
  glBindImageTexture(0, accum_.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 19, pendingState_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 22, pendingCounts_.id());
  trace_.use();
  gl::setLoopBudget(loopBudget_);
  const auto barrier = [] {
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_PIXEL_BUFFER_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT |
                    GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  };
  // Batches of about a quarter of a second each (the first batch is one sample and sets the
  // pace), so progress is reported and no dispatch runs for long.
  const int total = samples();
  int done = 0, batch = 1;
  while (done < total) {
    const int n = std::min(batch, total - done);
    const auto start = std::chrono::steady_clock::now();
    volume_.setBatch(done, n);
    glUniform2i(2, 0, 0);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 21, pending_[0].id());
    dispatch();
    barrier();
    // The pixels the loop budget stopped, continued until none is left.
    for (int list = 0, count = takePending(); count > 0; list ^= 1, count = takePending()) {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 20, pending_[list].id());
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 21, pending_[list ^ 1].id());
      glUniform2i(2, 1, count);
      glDispatchCompute(static_cast<GLuint>((count + 63) / 64), 1, 1);
      barrier();
      resumed_ += static_cast<std::uint64_t>(count);
    }
    glFinish();
    done += n;
    if (progress) progress(done, total);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    batch = std::clamp(static_cast<int>(0.25 * n / std::max(seconds, 1e-6)), 1, kMaxBatch);
  }
  for (GLuint unit : {0u, 3u, 6u, 7u, 8u, 9u}) glBindTextureUnit(unit, 0);
  gl::checkGl("volume pass");
}

}  // namespace cl
