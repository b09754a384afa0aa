#include "node/app/stats.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <functional>

namespace cl {

namespace {

std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

nlohmann::ordered_json passesJson(const std::vector<PassTime>& passes) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const PassTime& p : passes) out[p.name] = p.milliseconds;
  return out;
}

double passSum(const std::vector<PassTime>& passes) {
  double total = 0.0;
  for (const PassTime& p : passes) total += p.milliseconds;
  return total;
}

using Rows = std::vector<std::pair<std::string, double>>;

// Combines `ms` into the row of `name` (a name seen first gets a row at the end, so rows keep
// the order passes ran in).
template <class Combine>
void fold(Rows& rows, const std::string& name, double ms, Combine combine) {
  auto row = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.first == name; });
  if (row == rows.end())
    rows.emplace_back(name, ms);
  else
    row->second = combine(row->second, ms);
}

// Adds `passes` (name → ms) to `rows` as the slowest so far.
void foldSlowest(Rows& rows, const nlohmann::ordered_json& passes) {
  for (const auto& item : passes.items())
    fold(rows, item.key(), item.value().get<double>(),
         [](double a, double b) { return std::max(a, b); });
}

nlohmann::ordered_json rowsJson(const Rows& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [name, ms] : rows) out[name] = ms;
  return out;
}

}  // namespace

nlohmann::ordered_json rankStats(const mpi::Communicator& world, int localRank,
                                 const gl::ContextInfo& gl, const std::vector<FrameRecord>& frames,
                                 std::size_t triangles) {
  const FrameResult& frame = frames.front().result;
  nlohmann::ordered_json out = {
      {"rank", world.rank()},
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
      {"passes_ms", passesJson(frame.passes)},
      {"frame_ms", passSum(frame.passes)},
      {"bytes_sent", frame.bytesSent},
      {"compositor",
       {{"plan", frame.compositePlan},
        {"bytes_sent", frame.compositeBytes},
        {"bytes_read_in_place", frame.compositeBytesReadInPlace},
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
        {"resumed_pixels", frame.volume.resumed},
        {"lookups_per_path", frame.volume.paths
                                 ? static_cast<double>(frame.volume.lookups) / frame.volume.paths
                                 : 0.0}}}};
  if (!frame.forward.rounds.empty()) {
    const ForwardStats& f = frame.forward;
    nlohmann::ordered_json rounds = nlohmann::ordered_json::array();
    for (const ForwardRound& r : f.rounds)
      rounds.push_back({{"camera_units", r.cameraUnits},
                        {"camera_pixel_samples", r.cameraPixelSamples},
                        {"budget_ms", r.budgetMs},
                        {"paths_sent", r.pathsSent},
                        {"bytes_sent", r.bytesSent},
                        {"paths_received", r.pathsReceived},
                        {"bytes_received", r.bytesReceived},
                        {"paths_kept", r.pathsKept},
                        {"record_bytes_sent", r.recordBytesSent},
                        {"in_flight", r.inFlight},
                        {"incoming_ms", r.incomingMs},
                        {"trace_ms", r.traceMs},
                        {"exchange_ms", r.exchangeMs}});
    auto kinds = [](const std::array<std::uint64_t, kPathKinds>& v) {
      return nlohmann::ordered_json{{"path", v[0]}, {"transmittance", v[1]}, {"shadow", v[2]}};
    };
    out["forwarding"] = {{"rounds", f.rounds.size()},
                         {"samples_per_batch", f.samplesPerBatch},
                         {"camera_units", f.cameraUnits},
                         {"bytes_per_path", sizeof(ForwardedPath)},
                         {"launched", kinds(f.counters.launched)},
                         {"ended_here", kinds(f.counters.ended)},
                         {"suspended", f.counters.suspended},
                         {"lost", f.counters.lost},
                         {"deposits", f.counters.deposits},
                         {"arrivals_in_third_brick", f.counters.thirdBrick},
                         {"per_round", rounds}};
  }
  if (frames.size() > 1) {
    nlohmann::ordered_json perFrame = nlohmann::ordered_json::array();
    for (const FrameRecord& f : frames) perFrame.push_back(passesJson(f.result.passes));
    out["per_frame_passes_ms"] = perFrame;
  }
  return out;
}

nlohmann::ordered_json gatherStats(const mpi::Communicator& world,
                                   const nlohmann::ordered_json& mine,
                                   const std::vector<FrameRecord>& frames, const Config& config,
                                   std::size_t triangles, double setupMilliseconds,
                                   double totalMilliseconds) {
  const auto all = world.gather(mine.dump(), 0);
  if (world.rank() != 0) return nullptr;
  nlohmann::ordered_json ranks = nlohmann::ordered_json::array();
  for (const std::string& text : all) ranks.push_back(nlohmann::ordered_json::parse(text));

  // Frame k's passes at their slowest rank.
  const std::size_t n = frames.size();
  std::vector<Rows> slowest(n);
  for (const auto& rank : ranks)
    for (std::size_t k = 0; k < n; ++k)
      foldSlowest(slowest[k], n > 1 ? rank["per_frame_passes_ms"][k] : rank["passes_ms"]);
  auto frameJson = [&](std::size_t k) {
    return nlohmann::ordered_json{{"passes_ms", rowsJson(slowest[k])},
                                  {"frame_ms", frames[k].wallMs},
                                  {"post_ms", frames[k].postMs},
                                  {"write_ms", frames[k].writeMs},
                                  {"write_wait_ms", frames[k].writeWaitMs}};
  };
  nlohmann::ordered_json doc = {
      {"clusterlight", "0.1.0"},
      {"ranks", world.size()},
      {"mode", kRenderModes.name(config.render.mode)},
      {"config_file", config.file},
      {"image", {{"width", config.image.width}, {"height", config.image.height}}},
      {"triangles", triangles},
      {"frames", n},
      {"setup_ms", setupMilliseconds},
      {"total_ms", totalMilliseconds},
      {"first_frame", frameJson(0)}};
  if (n > 1) {
    // The steady state: the mean over frames 1 … n−1 of each figure.
    Rows mean;
    double frameMs = 0.0, postMs = 0.0, writeMs = 0.0, waitMs = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      for (const auto& [name, ms] : slowest[k]) fold(mean, name, ms, std::plus<>());
      frameMs += frames[k].wallMs, postMs += frames[k].postMs, writeMs += frames[k].writeMs,
          waitMs += frames[k].writeWaitMs;
    }
    const double steady = static_cast<double>(n - 1);
    for (auto& row : mean) row.second /= steady;
    frameMs /= steady, postMs /= steady, writeMs /= steady, waitMs /= steady;
    doc["steady_state"] = {{"frames", n - 1},
                           {"passes_ms", rowsJson(mean)},
                           {"frame_ms", frameMs},
                           {"post_ms", postMs},
                           {"write_ms", writeMs},
                           {"write_wait_ms", waitMs},
                           {"render_frames_per_second", 1000.0 / frameMs},
                           // A frame's files are written while the next renders: the period
                           // is the frame, its post-processing and any wait for the writer.
                           {"frames_per_second", 1000.0 / (frameMs + postMs + waitMs)}};
    nlohmann::ordered_json perFrame = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < n; ++k) perFrame.push_back(frameJson(k));
    doc["per_frame"] = perFrame;
  }
  doc["config"] = nlohmann::ordered_json::parse(config.resolved.dump());
  doc["per_rank"] = ranks;
  return doc;
}

std::vector<PassRow> passTable(const nlohmann::ordered_json& stats) {
  std::vector<PassRow> rows;
  for (const auto& item : stats["first_frame"]["passes_ms"].items())
    rows.push_back({item.key(), item.value().get<double>(), 0.0});
  if (stats.contains("steady_state"))
    for (const auto& item : stats["steady_state"]["passes_ms"].items()) {
      auto row = std::find_if(rows.begin(), rows.end(),
                              [&](const PassRow& r) { return r.name == item.key(); });
      if (row == rows.end()) row = rows.insert(rows.end(), PassRow{item.key(), 0.0, 0.0});
      row->steadyMs = item.value().get<double>();
    }
  return rows;
}

void printPassTable(const nlohmann::ordered_json& stats) {
  const bool sequence = stats.contains("steady_state");
  // The slowest rank sets each pass's time.
  if (sequence)
    std::printf("%-12s %12s %12s\n", "pass", "first ms", "steady ms");
  else
    std::printf("%-12s %12s\n", "pass", "max ms");
  for (const PassRow& r : passTable(stats))
    if (sequence)
      std::printf("%-12s %12.2f %12.2f\n", r.name.c_str(), r.firstMs, r.steadyMs);
    else
      std::printf("%-12s %12.2f\n", r.name.c_str(), r.firstMs);
  const auto& first = stats["first_frame"];
  if (sequence) {
    const auto& steady = stats["steady_state"];
    std::printf("%-12s %12.2f %12.2f\n", "frame", first["frame_ms"].get<double>(),
                steady["frame_ms"].get<double>());
    std::printf("%-12s %12.2f %12.2f\n", "post", first["post_ms"].get<double>(),
                steady["post_ms"].get<double>());
    std::printf("%-12s %12.2f %12.2f\n", "write", first["write_ms"].get<double>(),
                steady["write_ms"].get<double>());
    std::printf(
        "%-12s %12.2f %12.2f  (rank 0 waiting for files; written behind: less than write)\n",
        "write wait", first["write_wait_ms"].get<double>(), steady["write_wait_ms"].get<double>());
    std::printf(
        "steady state: %.2f frames/s rendered, %.2f frames/s written (%d frames after "
        "the first)\n",
        steady["render_frames_per_second"].get<double>(), steady["frames_per_second"].get<double>(),
        steady["frames"].get<int>());
  }
  std::printf("%-12s %12.2f  (GL context, programs, scene and volume, on rank 0)\n", "setup",
              stats["setup_ms"].get<double>());
}

}  // namespace cl
