#pragma once
// Rank 0's progress lines for long renders (none with --quiet): once a frame has run for 2 s,
// each pass as it ends; the volume's samples per pixel at most every 2 s with the time left at the
// pace so far; in a sequence, each frame as it ends with the time left. Short stills print
// nothing here.
#include <chrono>
#include <cstdint>
#include <string>

namespace cl {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  void frameStarted(int frame, int frames);
  void passDone(const std::string& name);
  void volumeSamples(int done, int total);
  // Brick mode's forwarding: after each round (a line at most every 2 s, as volumeSamples).
  void forwardRound(int round, std::uint64_t launched, std::uint64_t total, std::uint64_t inFlight);
  void frameDone();

 private:
  using Clock = std::chrono::steady_clock;
  [[nodiscard]] double sinceFrame() const;
  bool enabled_;
  int frame_ = 0, frames_ = 1;
  Clock::time_point sequenceStart_, frameStart_, volumeStart_;
  double volumeLast_ = 0.0;
};

}  // namespace cl
