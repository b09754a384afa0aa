#include "node/gl/readback.hpp"

#include "core/check.hpp"
#include "node/gl/check.hpp"

namespace cl::gl {

namespace {
constexpr GLenum kFormats[4] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};  // by component count
}  // namespace

void PixelReader::read(
    std::span<const ReadRequest> requests,
    const std::function<void(std::span<const std::span<const float>>)>& consume) {
  std::vector<std::size_t> offsets;
  std::size_t total = 0;
  for (const ReadRequest& r : requests) {
    CL_CHECK(r.components == 1 || r.components == 2 || r.components == 4);
    offsets.push_back(total);
    total += r.glRegion.area() * r.components * sizeof(float);
  }
  if (total == 0) {
    std::vector<std::span<const float>> empty(requests.size());
    consume(empty);
    return;
  }
  if (total > capacity_) {
    buffer_ = Buffer::create();
    glNamedBufferStorage(buffer_.id(), static_cast<GLsizeiptr>(total), nullptr, GL_MAP_READ_BIT);
    capacity_ = total;
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer_.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const ReadRequest& r = requests[i];
    const std::size_t bytes = r.glRegion.area() * r.components * sizeof(float);
    if (bytes == 0) continue;
    glGetTextureSubImage(r.texture, 0, r.glRegion.x, r.glRegion.y, 0, r.glRegion.width,
                         r.glRegion.height, 1, kFormats[r.components - 1], GL_FLOAT,
                         static_cast<GLsizei>(bytes),
                         reinterpret_cast<void*>(static_cast<std::uintptr_t>(offsets[i])));
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  GLsync fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  const GLenum waited = glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, 60'000'000'000ull);
  glDeleteSync(fence);
  CL_CHECK(waited == GL_ALREADY_SIGNALED || waited == GL_CONDITION_SATISFIED);
  const auto* mapped = static_cast<const std::byte*>(
      glMapNamedBufferRange(buffer_.id(), 0, static_cast<GLsizeiptr>(total), GL_MAP_READ_BIT));
  CL_CHECK(mapped != nullptr);
  std::vector<std::span<const float>> planes;
  for (std::size_t i = 0; i < requests.size(); ++i)
    planes.emplace_back(reinterpret_cast<const float*>(mapped + offsets[i]),
                        requests[i].glRegion.area() * requests[i].components);
  try {
    consume(planes);
  } catch (...) {
    glUnmapNamedBuffer(buffer_.id());
    throw;
  }
  glUnmapNamedBuffer(buffer_.id());
  checkGl("reading textures back");
}

}  // namespace cl::gl
