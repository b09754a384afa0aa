#pragma once
// A set of non-blocking messages on one communicator, completed together: how a compositing round
// exchanges pieces with every partner at once.
#include <cstddef>
#include <memory>
#include <span>

#include "mpi/communicator.hpp"

namespace cl::mpi {

class RequestSet {
 public:
  explicit RequestSet(const Communicator& comm);
  ~RequestSet();
  RequestSet(const RequestSet&) = delete;
  RequestSet& operator=(const RequestSet&) = delete;

  // The buffers must stay alive and untouched until waitAll() returns.
  void send(std::span<const std::byte> data, int dest, int tag);
  void recv(std::span<std::byte> data, int source, int tag);
  // Completes every message; checks that each receive got exactly its buffer's size.
  void waitAll();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// At most `slots` non-blocking messages in flight on one communicator, each in a slot of its own
// until it completes: a sliding window over a long exchange (compositor/transport.cpp), where a
// RequestSet of every message would be scanned whole at each completion.
class RequestWindow {
 public:
  RequestWindow(const Communicator& comm, std::size_t slots);
  ~RequestWindow();  // waits for the messages in flight
  RequestWindow(const RequestWindow&) = delete;
  RequestWindow& operator=(const RequestWindow&) = delete;

  // Into a free slot (InternalError if there is none); `id` comes back from waitAny. The buffers
  // must stay alive and untouched until the message completes. A send is synchronous (it
  // completes once the receiver has matched it): an eager one would free its slot at once, and
  // the window would no longer bound the messages in flight (a direct send at 256 simulated ranks
  // with SMPI's eager sends: every piece of a rank in flight together, 1.82 ms against 1.53 ms
  // with each send held until delivered).
  void send(std::span<const std::byte> data, int dest, int tag, std::size_t id);
  void recv(std::span<std::byte> data, int source, int tag, std::size_t id);
  // Completes one message in flight and frees its slot: its id (a receive checked to have filled
  // its buffer exactly), or kNone if none is in flight.
  [[nodiscard]] std::size_t waitAny();
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cl::mpi
