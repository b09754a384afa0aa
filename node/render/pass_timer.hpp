#pragma once
// Wall-clock times of a frame's passes, one lap per pass. A GPU pass is timed after glFinish, so
// its time is the GPU's work, not just the calls that queued it.
#include <epoxy/gl.h>

#include <chrono>
#include <vector>

#include "node/render/renderer.hpp"

namespace cl {

class PassTimer {
 public:
  explicit PassTimer(std::vector<PassTime>& out, const PassObserver* observer = nullptr)
      : out_(out), observer_(observer) {}
  // Ends the running pass and starts the next.
  void lap(const char* name, bool gpu = true) {
    if (gpu) glFinish();
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({name, std::chrono::duration<double, std::milli>(now - start_).count()});
    start_ = now;
    if (observer_ && *observer_) (*observer_)(name);
  }

 private:
  std::vector<PassTime>& out_;
  const PassObserver* observer_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace cl
