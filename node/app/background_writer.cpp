#include "node/app/background_writer.hpp"

#include <chrono>
#include <utility>

#include "core/check.hpp"

namespace cl {

BackgroundWriter::~BackgroundWriter() {
  if (inFlight_.valid()) inFlight_.wait();
}

double BackgroundWriter::wait() {
  if (!inFlight_.valid()) return -1.0;
  return inFlight_.get();  // rethrows the write's exception
}

void BackgroundWriter::start(std::function<void()> write) {
  CL_CHECK(!inFlight_.valid());
  inFlight_ = std::async(std::launch::async, [write = std::move(write)] {
    const auto start = std::chrono::steady_clock::now();
    write();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  });
}

}  // namespace cl
