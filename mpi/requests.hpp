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

}  // namespace cl::mpi
