#pragma once
// A communicator with typed point-to-point messages and collectives. The MPI handle stays in
// communicator.cpp, so no code outside mpi/ sees <mpi.h>. Copies share one handle and one
// byte counter (what this rank handed to MPI for sending: the bandwidth figure in the stats).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace cl::mpi {

enum class ReduceOp { kMin, kMax, kSum };

namespace detail {
enum class Type { kByte, kInt32, kInt64, kUInt64, kFloat, kDouble };
template <class T>
constexpr Type typeOf() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, std::int32_t>)
    return Type::kInt32;
  else if constexpr (std::is_same_v<U, std::int64_t>)
    return Type::kInt64;
  else if constexpr (std::is_same_v<U, std::uint64_t>)
    return Type::kUInt64;
  else if constexpr (std::is_same_v<U, float>)
    return Type::kFloat;
  else if constexpr (std::is_same_v<U, double>)
    return Type::kDouble;
  else {
    static_assert(std::is_trivially_copyable_v<U>, "messages carry trivially copyable types");
    return Type::kByte;
  }
}
}  // namespace detail

class Communicator {
 public:
  Communicator() = default;  // the null communicator (e.g. a rank left out of a split)
  [[nodiscard]] static Communicator world();

  [[nodiscard]] bool valid() const { return impl_ != nullptr; }
  [[nodiscard]] int rank() const;
  [[nodiscard]] int size() const;
  // Ranks with the same colour form a new communicator, ordered by key; colour < 0 gives null.
  [[nodiscard]] Communicator split(int color, int key) const;
  // The ranks that share this rank's node (MPI_COMM_TYPE_SHARED).
  [[nodiscard]] Communicator splitShared() const;
  // Whether `other` holds the same ranks in the same order (MPI_IDENT or MPI_CONGRUENT).
  [[nodiscard]] bool congruent(const Communicator& other) const;

  void barrier() const;

  template <class T>
  void send(std::span<const T> data, int dest, int tag) const {
    sendRaw(data.data(), data.size() * sizeof(T), dest, tag);
  }
  template <class T>
  void recv(std::span<T> data, int source, int tag) const {
    recvRaw(data.data(), data.size() * sizeof(T), source, tag);
  }

  // Receives `rows` rows of `rowBytes` bytes into memory `strideBytes` apart, starting at `first`
  // (a region of a larger image, received in place with no staging copy).
  void recvRows(std::byte* first, int rows, std::size_t rowBytes, std::size_t strideBytes,
                int source, int tag) const;

  template <class T>
  void allreduce(std::span<T> inout, ReduceOp op) const {
    static_assert(detail::typeOf<T>() != detail::Type::kByte, "reduce needs a numeric type");
    allreduceRaw(inout.data(), inout.size(), detail::typeOf<T>(), op);
  }
  template <class T>
  [[nodiscard]] T allreduce(T value, ReduceOp op) const {
    allreduce(std::span<T>(&value, 1), op);
    return value;
  }

  template <class T>
  void broadcast(std::span<T> data, int root) const {
    broadcastRaw(data.data(), data.size() * sizeof(T), root);
  }
  [[nodiscard]] std::string broadcast(const std::string& text, int root) const;

  // Every rank contributes a block of bytes; the root receives all blocks in rank order
  // (the others get an empty result).
  [[nodiscard]] std::vector<std::vector<std::byte>> gather(std::span<const std::byte> block,
                                                           int root) const;
  [[nodiscard]] std::vector<std::string> gather(const std::string& text, int root) const;
  // Every rank contributes `mine` (the same count on every rank); every rank receives all of
  // them in rank order (one MPI_Allgather).
  template <class T>
  [[nodiscard]] std::vector<T> allgather(std::span<const T> mine) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<T> all(mine.size() * static_cast<std::size_t>(size()));
    allgatherRaw(mine.data(), mine.size() * sizeof(T), all.data());
    return all;
  }

  // All-to-all of elements of `elementBytes` bytes: `data` holds counts[d] elements for each rank
  // d in rank order; returns what every rank sent this one, in source order, with `received[s]`
  // elements from rank s (one MPI_Alltoall of the counts, one MPI_Alltoallv of the elements).
  [[nodiscard]] std::vector<std::byte> exchange(std::span<const std::byte> data,
                                                std::span<const std::uint64_t> counts,
                                                std::size_t elementBytes,
                                                std::vector<std::uint64_t>& received) const;

  // Bytes this rank sent on this communicator (messages and collectives), its isolated()
  // duplicate's included.
  [[nodiscard]] std::uint64_t bytesSent() const;

  // A duplicate of this communicator (MPI_Comm_dup), made on the first call — a collective, so
  // every rank makes that call at the same point — and kept with this one. A module that sends
  // all its messages on it (the compositor) can never match another module's messages, whatever
  // the tags.
  [[nodiscard]] const Communicator& isolated() const;

 public:
  struct Impl;  // defined in mpi/communicator_impl.hpp, where <mpi.h> is

 private:
  friend class Arrival;
  friend class RequestSet;
  friend class RequestWindow;
  friend class WorkCounter;
  friend class SharedWindow;
  explicit Communicator(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  void sendRaw(const void* data, std::size_t bytes, int dest, int tag) const;
  void recvRaw(void* data, std::size_t bytes, int source, int tag) const;
  void allreduceRaw(void* data, std::size_t count, detail::Type type, ReduceOp op) const;
  void broadcastRaw(void* data, std::size_t bytes, int root) const;
  void allgatherRaw(const void* mine, std::size_t bytes, void* all) const;
  const Impl& impl() const;

  std::shared_ptr<Impl> impl_;
};

}  // namespace cl::mpi
