#pragma once
// Large pixel buffers that are about to be overwritten (received pieces, composited bands) need
// not be zero-filled first: this allocator default-initialises, so resize() leaves bytes as they
// are. At 4 megapixels a zero fill costs as much as moving the bytes over MPI.
// A buffer may also be placed in memory other than the heap — a BufferSource, such as the node's
// shared window (compositor/frame_memory.hpp) — where the allocator was given one; it falls back
// to the heap when the source has no room. Copies of a buffer are on the heap.
// The heap is reached through mpi/simulation.hpp: in a simulated run that approximates
// (scripts/simulate --shared-buffers) large buffers of every simulated rank share one physical
// block, so thousands of ranks fit in this machine; elsewhere it is operator new.
#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

#include "mpi/simulation.hpp"

namespace cl::compositor {

class BufferSource {
 public:
  virtual ~BufferSource() = default;
  // `bytes` of memory, or nullptr when there is no room.
  [[nodiscard]] virtual std::byte* allocate(std::size_t bytes) = 0;
  // Takes `p` back if it was handed out here; false otherwise.
  virtual bool release(std::byte* p) noexcept = 0;
};

template <class T>
struct DefaultInitAllocator {
  using value_type = T;
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  using propagate_on_container_copy_assignment = std::false_type;
  using is_always_equal = std::false_type;

  BufferSource* source = nullptr;

  DefaultInitAllocator() = default;
  explicit DefaultInitAllocator(BufferSource* from) noexcept : source(from) {}
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>& other) noexcept : source(other.source) {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (source != nullptr)
      if (std::byte* p = source->allocate(n * sizeof(T))) return reinterpret_cast<T*>(p);
    return static_cast<T*>(mpi::allocateBuffer(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (source != nullptr && source->release(reinterpret_cast<std::byte*>(p))) return;
    mpi::releaseBuffer(p, n * sizeof(T));
  }
  [[nodiscard]] DefaultInitAllocator select_on_container_copy_construction() const { return {}; }

  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const DefaultInitAllocator<U>& other) const noexcept {
    return source == other.source;
  }
};

using ByteBuffer = std::vector<std::byte, DefaultInitAllocator<std::byte>>;

}  // namespace cl::compositor
