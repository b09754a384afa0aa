#include "node/app/progress.hpp"

#include <spdlog/spdlog.h>

namespace cl {

namespace {
constexpr double kQuietSeconds = 2.0;  // below this a frame reports nothing; the lines' spacing
}  // namespace

double Progress::sinceFrame() const {
  return std::chrono::duration<double>(Clock::now() - frameStart_).count();
}

void Progress::frameStarted(int frame, int frames) {
  frame_ = frame, frames_ = frames;
  frameStart_ = Clock::now();
  if (frame == 0) sequenceStart_ = frameStart_;
}

void Progress::passDone(const std::string& name) {
  if (!enabled_ || sinceFrame() < kQuietSeconds) return;
  if (frames_ > 1)
    spdlog::info("frame {}/{}: {} done, {:.1f} s", frame_ + 1, frames_, name, sinceFrame());
  else
    spdlog::info("{} done, {:.1f} s", name, sinceFrame());
}

void Progress::volumeSamples(int done, int total) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (done <= 1) volumeStart_ = now, volumeLast_ = 0.0;  // a render's first batch is one sample
  const double elapsed = std::chrono::duration<double>(now - volumeStart_).count();
  if (sinceFrame() < kQuietSeconds || (done < total && elapsed - volumeLast_ < kQuietSeconds))
    return;
  volumeLast_ = elapsed;
  const double left = done > 0 ? elapsed * (total - done) / done : 0.0;
  spdlog::info("volume: {}/{} samples per pixel, {:.1f} s, about {:.1f} s left", done, total,
               elapsed, left);
}

void Progress::forwardRound(int round, std::uint64_t launched, std::uint64_t total,
                            std::uint64_t inFlight) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (round == 0) volumeStart_ = now, volumeLast_ = 0.0;
  const double elapsed = std::chrono::duration<double>(now - volumeStart_).count();
  if (sinceFrame() < kQuietSeconds || elapsed - volumeLast_ < kQuietSeconds) return;
  volumeLast_ = elapsed;
  spdlog::info("volume: round {}, {}/{} camera jobs launched, {} paths in flight, {:.1f} s",
               round + 1, launched, total, inFlight, elapsed);
}

void Progress::frameDone() {
  if (!enabled_ || frames_ <= 1) return;
  const double total = std::chrono::duration<double>(Clock::now() - sequenceStart_).count();
  const int done = frame_ + 1;
  const double left = total * (frames_ - done) / done;
  spdlog::info("frame {}/{} written: {:.2f} s, about {:.1f} s left", done, frames_, sinceFrame(),
               left);
}

}  // namespace cl
