#include "node/stats.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>

namespace cl {

namespace {
std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}
}  // namespace

nlohmann::ordered_json rankStats(const mpi::Communicator& world, int localRank,
                                 const gl::ContextInfo& gl, const FrameResult& frame,
                                 std::size_t triangles) {
  nlohmann::ordered_json passes = nlohmann::ordered_json::object();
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
          {"bytes_sent", frame.bytesSent},
          {"compositor",
           {{"plan", frame.compositePlan},
            {"bytes_sent", frame.compositeBytes},
            {"ms",
             [&] {
               for (const PassTime& p : frame.passes)
                 if (p.name == "composite") return p.milliseconds;
               return 0.0;
             }()}}},
          {"triangles", triangles},
          {"volume",
           {{"paths", frame.volume.paths},
            {"lookups", frame.volume.lookups},
            {"tentative_collisions", frame.volume.tentative},
            {"real_collisions", frame.volume.realCollisions},
            {"dda_steps", frame.volume.ddaSteps},
            {"lookups_per_path",
             frame.volume.paths ? static_cast<double>(frame.volume.lookups) / frame.volume.paths
                                : 0.0}}}};
}

nlohmann::ordered_json gatherStats(const mpi::Communicator& world,
                                   const nlohmann::ordered_json& mine, const Config& config,
                                   std::size_t triangles, double totalMilliseconds) {
  const auto all = world.gather(mine.dump(), 0);
  if (world.rank() != 0) return nullptr;
  nlohmann::ordered_json ranks = nlohmann::ordered_json::array();
  for (const std::string& text : all) ranks.push_back(nlohmann::ordered_json::parse(text));
  return {{"clusterlight", "0.1.0"},
          {"ranks", world.size()},
          {"mode", config.render.mode},
          {"config_file", config.file},
          {"image", {{"width", config.image.width}, {"height", config.image.height}}},
          {"triangles", triangles},
          {"total_ms", totalMilliseconds},
          {"config", nlohmann::ordered_json::parse(config.resolved.dump())},
          {"per_rank", ranks}};
}

std::vector<std::pair<std::string, double>> slowestPasses(const nlohmann::ordered_json& stats) {
  std::vector<std::pair<std::string, double>> rows;
  for (const auto& rank : stats["per_rank"])
    for (const auto& [name, ms] : rank["passes_ms"].items()) {
      auto row =
          std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.first == name; });
      if (row == rows.end())
        rows.emplace_back(name, ms.get<double>());
      else
        row->second = std::max(row->second, ms.get<double>());
    }
  return rows;
}

}  // namespace cl
