#include "compositor/frame_memory.hpp"

#include <algorithm>

namespace cl::compositor {

FrameMemory::FrameMemory(const mpi::Communicator& comm, std::size_t bytes, int nodeColour)
    : window_(comm, bytes, nodeColour) {}

std::byte* FrameMemory::allocate(std::size_t bytes) {
  const std::span<std::byte> segment = window_.mine();
  if (bytes == 0 || segment.empty()) return nullptr;
  const std::lock_guard lock(mutex_);
  // First fit between the buffers in use, each starting on a 64-byte boundary.
  std::size_t at = 0;
  auto gap = used_.begin();
  for (; gap != used_.end(); ++gap) {
    if (gap->first >= at + bytes) break;
    at = (gap->first + gap->second + kAlign - 1) / kAlign * kAlign;
  }
  if (at + bytes > segment.size()) return nullptr;
  used_.insert(gap, {at, bytes});
  return segment.data() + at;
}

bool FrameMemory::release(std::byte* p) noexcept {
  const std::span<std::byte> segment = window_.mine();
  if (p < segment.data() || p >= segment.data() + segment.size()) return false;
  const std::lock_guard lock(mutex_);
  const auto at = static_cast<std::size_t>(p - segment.data());
  const auto it =
      std::find_if(used_.begin(), used_.end(), [&](const auto& u) { return u.first == at; });
  if (it == used_.end()) return false;
  used_.erase(it);
  return true;
}

std::optional<std::size_t> FrameMemory::offsetOf(const std::byte* p, std::size_t bytes) const {
  const std::span<std::byte> segment = window_.mine();
  if (p == nullptr || p < segment.data() || p + bytes > segment.data() + segment.size())
    return std::nullopt;
  return static_cast<std::size_t>(p - segment.data());
}

std::size_t FrameMemory::inUse() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& u : used_) n += u.second;
  return n;
}

}  // namespace cl::compositor
