#include "node/gl/readback.hpp"

#include <cstring>

#include "mpi/check.hpp"
#include "node/gl/egl_context.hpp"
#include "node/gl/objects.hpp"

namespace cl::gl {

std::vector<std::vector<float>> readTextures(std::span<const ReadRequest> requests) {
  std::vector<std::size_t> offsets;
  std::size_t total = 0;
  for (const ReadRequest& r : requests) {
    CL_CHECK(r.components == 1 || r.components == 4);
    offsets.push_back(total);
    total += r.glRegion.area() * r.components * sizeof(float);
  }
  std::vector<std::vector<float>> out(requests.size());
  if (total == 0) return out;

  Buffer pbo = Buffer::create();
  glNamedBufferStorage(pbo.id(), static_cast<GLsizeiptr>(total), nullptr, GL_MAP_READ_BIT);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbo.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const ReadRequest& r = requests[i];
    const std::size_t bytes = r.glRegion.area() * r.components * sizeof(float);
    if (bytes == 0) continue;
    glGetTextureSubImage(r.texture, 0, r.glRegion.x, r.glRegion.y, 0, r.glRegion.width,
                         r.glRegion.height, 1, r.components == 1 ? GL_RED : GL_RGBA, GL_FLOAT,
                         static_cast<GLsizei>(bytes),
                         reinterpret_cast<void*>(static_cast<std::uintptr_t>(offsets[i])));
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  GLsync fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  const GLenum waited = glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, 60'000'000'000ull);
  glDeleteSync(fence);
  CL_CHECK(waited == GL_ALREADY_SIGNALED || waited == GL_CONDITION_SATISFIED);
  const auto* mapped = static_cast<const std::byte*>(
      glMapNamedBufferRange(pbo.id(), 0, static_cast<GLsizeiptr>(total), GL_MAP_READ_BIT));
  CL_CHECK(mapped != nullptr);
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const ReadRequest& r = requests[i];
    out[i].resize(r.glRegion.area() * r.components);
    if (!out[i].empty())
      std::memcpy(out[i].data(), mapped + offsets[i], out[i].size() * sizeof(float));
  }
  glUnmapNamedBuffer(pbo.id());
  checkGl("reading textures back");
  return out;
}

}  // namespace cl::gl
