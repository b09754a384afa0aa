#pragma once
// Output files under their temporary names, removed if a termination signal (SIGTERM from scancel
// or mpirun, SIGINT, SIGHUP) ends the process before they are moved into place: a stopped job
// leaves no partial file. The handler only unlinks (async-signal-safe), then lets the signal end
// the process as it would have.
#include <string>

namespace cl {

// Installs the handler for SIGTERM, SIGINT and SIGHUP (once, at start).
void removePartialFilesOnSignal();

// Registered while it lives (from any thread): a signal then removes the file at `path`.
class PartialFile {
 public:
  explicit PartialFile(const std::string& path);
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

 private:
  int slot_ = -1;  // -1: no free slot (the file is then only removed on ordinary failures)
};

}  // namespace cl
