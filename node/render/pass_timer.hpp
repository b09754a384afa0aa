#pragma once
// Times of a frame's passes, one lap per pass, without stalling the GPU between passes. A GPU lap
// (GL commands only, no read-back) ends with a GL timestamp query, and its time is the GPU's from
// the previous lap's timestamp to its own; a host lap (a read-back, MPI, host work) is timed by
// the wall clock, which includes waiting for the GPU work it reads. The timestamps are read back
// once, by finish(), after the frame's last read-back (docs/design.md, timing).
#include <epoxy/gl.h>

#include <chrono>
#include <vector>

#include "node/render/renderer.hpp"

namespace cl {

class PassTimer {
 public:
  // `gl`: a GL context is current and GPU laps are timed by timestamps; without, every lap is
  // timed by the wall clock.
  explicit PassTimer(std::vector<PassTime>& out, const PassObserver* observer = nullptr,
                     bool gl = true);
  ~PassTimer();
  PassTimer(const PassTimer&) = delete;
  PassTimer& operator=(const PassTimer&) = delete;

  // Ends the running pass and starts the next.
  void lap(const char* name, bool gpu = true);
  // Reads the timestamps back and sets the GPU laps' times in `out` (waits for the GPU to reach the
  // last lap, once). Call before the times are used; later laps are not allowed.
  void finish();

 private:
  struct GpuLap {
    std::size_t index;  // in out_
    GLuint query;       // the timestamp at the lap's end
    GLuint previous;    // the timestamp at the lap's start
  };
  [[nodiscard]] GLuint stamp();

  std::vector<PassTime>& out_;
  const PassObserver* observer_;
  bool gl_;
  bool finished_ = false;
  std::vector<GLuint> queries_;
  std::vector<GpuLap> gpuLaps_;
  GLuint last_ = 0;  // the timestamp at the running lap's start
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace cl
