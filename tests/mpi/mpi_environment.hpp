#pragma once
// Each rank of an MPI test gets its own GL context, created on first use (tests that need none
// don't pay for it).
#include <gtest/gtest.h>

#include <memory>

#include "mpi/communicator.hpp"
#include "node/gl/egl_context.hpp"

namespace cl::testing {

class MpiGlEnvironment : public ::testing::Environment {
 public:
  void TearDown() override { context_.reset(); }
  static gl::EglContext& context() {
    if (!context_) context_ = std::make_unique<gl::EglContext>(gl::ContextOptions{0, false});
    return *context_;
  }

 private:
  static inline std::unique_ptr<gl::EglContext> context_;
};

// The first `n` ranks of world as one communicator (null on the others). Collective on world.
inline mpi::Communicator firstRanks(const mpi::Communicator& world, int n) {
  return world.split(world.rank() < n ? 0 : -1, world.rank());
}

}  // namespace cl::testing
