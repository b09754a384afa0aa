#include "node/stats.hpp"

#include <unistd.h>

#include <climits>

namespace cl {

namespace {
std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}
}  // namespace

nlohmann::json rankStats(const mpi::Communicator& world, int localRank, const gl::ContextInfo& gl,
                         const FrameResult& frame) {
  nlohmann::json passes = nlohmann::json::object();
  double total = 0.0;
  for (const PassTime& p : frame.passes) {
    passes[p.name] = p.milliseconds;
    total += p.milliseconds;
  }
  return {{"rank", world.rank()},
          {"local_rank", localRank},
          {"host", hostName()},
          {"gl",
           {{"platform", gl.platform},
            {"device", gl.deviceIndex},
            {"vendor", gl.vendor},
            {"renderer", gl.renderer},
            {"version", gl.version}}},
          {"region",
           {{"x", frame.region.x},
            {"y", frame.region.y},
            {"width", frame.region.width},
            {"height", frame.region.height}}},
          {"passes_ms", passes},
          {"frame_ms", total},
          {"bytes_sent", frame.bytesSent}};
}

nlohmann::json gatherStats(const mpi::Communicator& world, const nlohmann::json& mine,
                           const Config& config, std::size_t triangles, double totalMilliseconds) {
  const auto all = world.gather(mine.dump(), 0);
  if (world.rank() != 0) return nullptr;
  nlohmann::json ranks = nlohmann::json::array();
  for (const std::string& text : all) ranks.push_back(nlohmann::json::parse(text));
  return {{"clusterlight", "0.1.0"},
          {"ranks", world.size()},
          {"mode", config.render.mode},
          {"config_file", config.file},
          {"image", {{"width", config.image.width}, {"height", config.image.height}}},
          {"triangles", triangles},
          {"total_ms", totalMilliseconds},
          {"config", config.resolved},
          {"per_rank", ranks}};
}

}  // namespace cl
