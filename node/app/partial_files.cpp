#include "node/app/partial_files.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>

namespace cl {

namespace {

// A fixed table the handler can read without allocating: a frame's EXR, PNG and stats, and the
// write-behind thread's next frame, with room to spare.
constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;

struct Slot {
  std::atomic<bool> used{false};
  std::array<char, kPathBytes> path{};
};
std::array<Slot, kSlots> slots;
std::atomic<bool> claimed[kSlots];

void onSignal(int signal) {
  for (Slot& s : slots)
    if (s.used.load(std::memory_order_acquire)) unlink(s.path.data());
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace

void removePartialFilesOnSignal() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaction(s, &action, nullptr);
}

PartialFile::PartialFile(const std::string& path) {
  if (path.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!claimed[i].compare_exchange_strong(expected, true)) continue;
    std::memcpy(slots[i].path.data(), path.c_str(), path.size() + 1);
    slots[i].used.store(true, std::memory_order_release);
    slot_ = i;
    return;
  }
}

PartialFile::~PartialFile() {
  if (slot_ < 0) return;
  slots[slot_].used.store(false, std::memory_order_release);
  claimed[slot_].store(false);
}

}  // namespace cl
