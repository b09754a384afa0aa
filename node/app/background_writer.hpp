#pragma once
// A sequence's files written on a thread of their own while the next frame renders: at most one
// write in flight, so the root holds at most one extra frame. A write's failure (an InputError,
// say a full disk) comes out of the next wait() — before another frame is written — so the
// caller can end every rank as for any other failed collective phase. A frame's files appear
// only once all of them are written (writeOutputs), so a failed write leaves none of its files.
#include <functional>
#include <future>

namespace cl {

class BackgroundWriter {
 public:
  BackgroundWriter() = default;
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;
  // Lets a write in flight finish (its error, if any, is dropped: the caller is already ending).
  ~BackgroundWriter();

  // Waits for the write in flight and rethrows its error. Returns how long that write took (ms),
  // or a negative value if none was in flight.
  double wait();

  // Starts `write` on its own thread; a write must not be in flight (call wait() first).
  void start(std::function<void()> write);

 private:
  std::future<double> inFlight_;
};

}  // namespace cl
