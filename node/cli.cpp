#include "node/cli.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "clusterlight_revision.hpp"
#include "mpi/error_policy.hpp"
#include "node/brick_frame.hpp"
#include "node/bricks.hpp"
#include "node/config_file.hpp"
#include "node/frame.hpp"
#include "node/gl/egl_context.hpp"
#include "node/logging.hpp"
#include "node/output.hpp"
#include "node/passes/post_pass.hpp"
#include "node/reference/reference_command.hpp"
#include "node/renderer.hpp"
#include "node/scene/config.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume.hpp"
#include "node/stats.hpp"
#include "node/volume_data.hpp"

namespace cl {

namespace {

// Debug builds get a GL debug context whose messages go to the log.
#ifdef NDEBUG
constexpr bool kDebugBuild = false;
#else
constexpr bool kDebugBuild = true;
#endif

struct Options {
  std::string config;
  std::string output;
  std::vector<std::string> sets;
  std::string mode;
  std::string strategy;
  std::string stats;
  bool quiet = false;
  bool verbose = false;
};

int localRankOf(const mpi::Communicator& world) {
  return world.splitShared().rank();
}

int runInfo(const mpi::Communicator& world) {
  const int local = localRankOf(world);
  const std::string line = mpi::collectively(world, [&] {
    gl::EglContext context({local, false});
    const auto& i = context.info();
    char buffer[1024];
    std::snprintf(
        buffer, sizeof buffer,
        "rank %d/%d  local rank %d  EGL %s%s  GL vendor: %s | renderer: %s | version: %s",
        world.rank(), world.size(), local, i.platform.c_str(),
        i.deviceIndex >= 0
            ? (" " + std::to_string(i.deviceIndex) + "/" + std::to_string(i.deviceCount)).c_str()
            : "",
        i.vendor.c_str(), i.renderer.c_str(), i.version.c_str());
    return std::string(buffer);
  });
  const auto lines = world.gather(line, 0);
  for (const auto& l : lines) std::cout << l << "\n";
  std::cout.flush();
  return kExitOk;
}

// Rank 0's progress of the volume's samples: a line at most every 2 s, with the time left at the
// pace so far. (std::function keeps its own copy, which the calls update.)
struct VolumeProgressLine {
  std::chrono::steady_clock::time_point start;
  double last = 0.0;
  void operator()(int done, int total) {
    const auto now = std::chrono::steady_clock::now();
    if (done <= 1) start = now, last = 0.0;  // a render's first batch is one sample
    const double elapsed = std::chrono::duration<double>(now - start).count();
    if (done < total && elapsed - last < 2.0) return;
    last = elapsed;
    const double left = done > 0 ? elapsed * (total - done) / done : 0.0;
    spdlog::info("volume: {}/{} samples per pixel, {:.1f} s, about {:.1f} s left", done, total,
                 elapsed, left);
  }
};

int runRender(const mpi::Communicator& world, Options options) {
  const auto start = std::chrono::steady_clock::now();
  const bool isRoot = world.rank() == 0;

  // Phase 1: the root checks the output path and reads the config; every rank parses the text.
  const std::string configName = options.config.empty() ? kDefaultConfigName : options.config;
  if (options.output.empty()) {
    const std::string stem =
        options.config.empty() ? "default" : std::filesystem::path(options.config).stem().string();
    options.output = "out/" + stem + ".exr";
  }
  const OutputFiles files{options.output, pngPathFor(options.output), {}, {}};
  if (!options.mode.empty()) options.sets.push_back("render.mode=" + options.mode);
  if (!options.strategy.empty()) options.sets.push_back("compositor.strategy=" + options.strategy);
  const Config config = loadConfig(world, options.config, options.sets, [&] {
    checkOutputPath(files.exr);
    if (!options.stats.empty()) {
      const std::filesystem::path dir = std::filesystem::path(options.stats).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw InputError(options.stats + ": the stats folder '" + dir.string() +
                         "' does not exist");
    }
  });

  Scene scene = mpi::collectively(world, [&] {
    // The compositing plan must fit the rank count (radix-k factors): bad input, found now.
    if (config.render.mode == "bricks")
      (void)compositor::planComposite(world.size(), config.compositor, 0);
    return buildScene(config);
  });
  // The volume's box from the file's metadata (or the procedural's settings), on every rank: a bad
  // file is found by all of them. It joins the scene's bounds (the sun's projection, the bricks).
  const bool bricks = config.render.mode == "bricks";
  std::optional<VolumeExtent> extent;
  if (config.volume.enabled()) {
    extent = mpi::collectively(world, [&] { return volumeExtent(config.volume); });
    scene.bounds.extend(extent->bounds);
  }
  // Brick mode: every rank keeps only its brick's triangles (the whole scene's bounds stay) and
  // its brick's block of the volume.
  const mpi::KdTree tree =
      brickTree(scene, bricks ? world.size() : 1, extent ? &extent->bounds : nullptr);
  const Scene mine = bricks ? brickScene(scene, tree, world.rank()) : Scene();
  const Scene& drawn = bricks ? mine : scene;
  std::optional<VolumeData> volume;
  if (extent) {
    const Bounds brick = brickBounds(tree, world.rank());
    volume = mpi::collectively(world, [&] {
      return volumeData(config.volume, *extent, bricks ? &brick : nullptr, world.rank());
    });
    spdlog::info("volume: {} voxels in this rank's block ({}×{}×{}), sampler {}",
                 volume->block.values.size(), volume->block.size.x, volume->block.size.y,
                 volume->block.size.z, samplerName(config.volume.sampler));
  }
  spdlog::info("{}: {}×{} pixels, {} objects, {} triangles, {} rank(s), mode {}", configName,
               config.image.width, config.image.height, config.objects.size(),
               scene.triangleCount(), world.size(), config.render.mode);

  // Phase 3: GL context and programs on every rank.
  const int local = localRankOf(world);
  std::unique_ptr<gl::EglContext> context;
  std::unique_ptr<Renderer> renderer;
  mpi::collectively(world, [&] {
    context =
        std::make_unique<gl::EglContext>(gl::ContextOptions{local, options.verbose || kDebugBuild});
    renderer = std::make_unique<Renderer>(config, drawn, scene.bounds, volume ? &*volume : nullptr);
  });
  if (isRoot && !options.quiet && volume) renderer->setProgress(VolumeProgressLine{});
  spdlog::info("GL: {} ({}, EGL {})", context->info().renderer, context->info().version,
               context->info().platform);

  // Phase 4: the frame. A failure here may be one rank's alone: it aborts the job (main).
  const FrameResult frame = bricks ? renderBrickFrame(world, *renderer, config, tree)
                                   : renderFrame(world, *renderer, config);

  const double totalMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::ordered_json stats =
      gatherStats(world, rankStats(world, local, context->info(), frame, drawn.triangleCount()),
                  config, scene.triangleCount(), totalMs);

  // Phase 5: the root writes the files; every rank learns whether it worked.
  mpi::collectively(world, [&] {
    if (!isRoot) return;
    const std::vector<std::pair<std::string, std::string>> attributes = {
        {"clusterlight/config", config.resolved.dump()},
        {"clusterlight/ranks", std::to_string(world.size())},
        {"clusterlight/mode", config.render.mode},
        {"clusterlight/strategy", frame.compositePlan.empty() ? "none" : frame.compositePlan},
        {"clusterlight/revision", CLUSTERLIGHT_REVISION},
        {"clusterlight/version", CLUSTERLIGHT_VERSION}};
    OutputFiles outputs = files;
    outputs.stats = options.stats;
    if (!options.stats.empty()) outputs.statsText = stats.dump(2) + "\n";
    // Post-processing on the gathered frame (node/passes/post_pass.hpp says why here).
    PostPass post(config.bloom, config.tonemap, config.image.width, config.image.height, config.dof,
                  config.camera.fovYDegrees);
    const compositor::Image display = post.run(frame.image, frame.logAverage);
    writeOutputs(frame.image, outputs, &display, attributes);
  });

  if (isRoot && !options.quiet) {
    std::printf("wrote %s and %s (%d×%d, %d rank%s, %s mode)\n", files.exr.c_str(),
                files.png.c_str(), config.image.width, config.image.height, world.size(),
                world.size() == 1 ? "" : "s", config.render.mode.c_str());
    // The slowest rank sets each pass's time.
    std::printf("%-10s %12s\n", "pass", "max ms");
    for (const auto& [name, ms] : slowestPasses(stats))
      std::printf("%-10s %12.2f\n", name.c_str(), ms);
    std::printf("%-10s %12.2f  (launch to written files, on rank 0)\n", "total", totalMs);
    if (!options.stats.empty()) std::printf("stats: %s\n", options.stats.c_str());
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace

int runCli(const mpi::Communicator& world, int argc, char** argv) {
  Options options;
  CLI::App app{
      "clusterlight: a distributed renderer of real-time global-illumination approximations"};
  app.require_subcommand(1);
  auto* render = app.add_subcommand("render", "Render a scene to OUT.exr and OUT.png");
  render->add_option("config", options.config,
                     "Scene config (TOML); the embedded configs/default.toml if left out");
  render->add_option("-o,--output", options.output, "Output EXR (default out/<config name>.exr)");
  render->add_option("--set", options.sets, "Override a config value: key=value (repeatable)")
      ->take_all();
  render->add_option("--mode", options.mode, "Decomposition: tiles or bricks");
  render->add_option("--strategy", options.strategy,
                     "Compositing (brick mode): auto, direct-send, binary-swap, radix-k");
  render->add_option("--stats", options.stats, "Write per-rank timings and bytes as JSON");
  render->add_flag("-q,--quiet", options.quiet, "Only warnings and errors");
  render->add_flag("-v,--verbose", options.verbose, "Debug logs on every rank, GL debug output");
  auto* info = app.add_subcommand("info", "Print each rank's MPI place and GL renderer");
  ReferenceOptions reference;
  auto* referenceCommand =
      app.add_subcommand("reference", "Ground truth by ray tracing (Embree) for an approximation");
  referenceCommand->require_subcommand(1);
  auto* referenceAo = referenceCommand->add_subcommand(
      "ao", "Obscurance, tangent-sphere volume and interreflection references to REF.exr");
  referenceAo->add_option("config", reference.config,
                          "Scene config (TOML); the embedded configs/default.toml if left out");
  referenceAo->add_option("-o,--output", reference.output,
                          "Output EXR (default out/<config name>.ao-reference.exr)");
  referenceAo->add_option("--set", reference.sets, "Override a config value: key=value")
      ->take_all();
  referenceAo->add_option("--error", reference.error,
                          "Per-pixel 95% half-width to reach (default 0.01)");
  referenceAo->add_option("--max-rays", reference.maxRays, "Ray limit per pixel (default 16384)");
  referenceAo->add_flag("-q,--quiet", reference.quiet, "Only warnings and errors");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    if (world.rank() == 0) std::cout << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    if (world.rank() == 0) std::cout << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same arguments and fails the same way; rank 0 reports.
    mpi::agree(world, mpi::Failure{kExitBadInput, std::string("command line: ") + e.what() +
                                                      " (run with --help for usage)"});
  }
  if (referenceAo->parsed()) options.quiet = reference.quiet;
  setupLogging(world.rank(), options.quiet     ? Verbosity::kQuiet
                             : options.verbose ? Verbosity::kVerbose
                                               : Verbosity::kNormal);
  if (info->parsed()) return runInfo(world);
  if (referenceAo->parsed()) return runReferenceAo(world, reference);
  return runRender(world, options);
}

}  // namespace cl
