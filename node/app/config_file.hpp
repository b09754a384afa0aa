#pragma once
// Reading a config for a command, collectively: the root checks the output path and reads the
// file (or takes the embedded default), every rank gets the text and parses it the same way, so
// bad input fails on every rank with one message.
#include <functional>
#include <string>
#include <vector>

#include "mpi/communicator.hpp"
#include "node/config/config.hpp"

namespace cl {

// Throws InputError for a missing, unreadable or folder path.
[[nodiscard]] std::string readConfigFile(const std::string& path);

// Collective. `path` empty: the embedded default. `checkOnRoot` runs on the root before reading
// (output paths); its InputError ends every rank like a config error.
[[nodiscard]] Config loadConfig(const mpi::Communicator& world, const std::string& path,
                                const std::vector<std::string>& overrides,
                                const std::function<void()>& checkOnRoot);

}  // namespace cl
