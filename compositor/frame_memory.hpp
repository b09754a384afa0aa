#pragma once
// Fragments in the node's shared memory: a BufferSource on an mpi::SharedWindow. A producer that
// builds its fragment here (Fragment's constructor with a source) lets the compositor read the
// pieces of node partners in place instead of receiving copies: a partner on the same node reads
// the rows straight from this rank's segment (see compositor/strategy.hpp). Buffers that do not
// fit fall back to the heap and are composited through messages, as are partners on other nodes.
#include <cstddef>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "compositor/byte_buffer.hpp"
#include "mpi/shared_window.hpp"

namespace cl::compositor {

class FrameMemory final : public BufferSource {
 public:
  // Collective over `comm`: `bytes` of shared memory a rank (see mpi::SharedWindow for
  // nodeColour). Every buffer taken from it must be gone before it is destroyed.
  FrameMemory(const mpi::Communicator& comm, std::size_t bytes, int nodeColour = -1);

  std::byte* allocate(std::size_t bytes) override;
  bool release(std::byte* p) noexcept override;

  [[nodiscard]] const mpi::SharedWindow& window() const { return window_; }
  // Where `p` (with `bytes` after it) lies in this rank's segment, if it does.
  [[nodiscard]] std::optional<std::size_t> offsetOf(const std::byte* p, std::size_t bytes) const;
  // Bytes handed out now.
  [[nodiscard]] std::size_t inUse() const;

 private:
  static constexpr std::size_t kAlign = 64;
  mpi::SharedWindow window_;
  mutable std::mutex mutex_;
  std::vector<std::pair<std::size_t, std::size_t>> used_;  // (offset, bytes), by offset
};

}  // namespace cl::compositor
