#pragma once
// spdlog with the rank in every line. Rank 0 logs at info; the others only warnings and errors,
// unless verbose.
namespace cl {

enum class Verbosity { kQuiet, kNormal, kVerbose };

void setupLogging(int rank, Verbosity verbosity);

}  // namespace cl
