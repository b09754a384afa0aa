#pragma once
// Large pixel buffers that are about to be overwritten (received pieces, composited bands) need
// not be zero-filled first: this allocator default-initialises, so resize() leaves bytes as they
// are. At 4 megapixels a zero fill costs as much as moving the bytes over MPI.
#include <cstddef>
#include <memory>
#include <vector>

namespace cl::compositor {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

using ByteBuffer = std::vector<std::byte, DefaultInitAllocator<std::byte>>;

}  // namespace cl::compositor
