#include "node/app/config_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "mpi/error_policy.hpp"
#include "node/config/config.hpp"

namespace cl {

std::string readConfigFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": config file not found");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a folder, not a config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open config file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read config file");
  return text.str();
}

Config loadConfig(const mpi::Communicator& world, const std::string& path,
                  const std::vector<std::string>& overrides,
                  const std::function<void()>& checkOnRoot) {
  std::string text = mpi::collectively(world, [&] {
    if (world.rank() != 0) return std::string();
    if (checkOnRoot) checkOnRoot();
    return path.empty() ? defaultConfigText() : readConfigFile(path);
  });
  text = world.broadcast(text, 0);
  const std::string name = path.empty() ? kDefaultConfigName : path;
  return mpi::collectively(world, [&] { return parseConfig(text, name, overrides); });
}

}  // namespace cl
