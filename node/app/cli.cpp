#include "node/app/cli.hpp"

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
#include "compositor/frame_memory.hpp"
#include "decomp/tile_grid.hpp"
#include "mpi/error_policy.hpp"
#include "node/app/background_writer.hpp"
#include "node/app/config_file.hpp"
#include "node/app/logging.hpp"
#include "node/app/output.hpp"
#include "node/app/progress.hpp"
#include "node/app/reference_command.hpp"
#include "node/app/resources.hpp"
#include "node/app/stats.hpp"
#include "node/config/config.hpp"
#include "node/frame/brick_frame.hpp"
#include "node/frame/bricks.hpp"
#include "node/frame/tile_frame.hpp"
#include "node/gl/egl_context.hpp"
#include "node/gl/limits.hpp"
#include "node/passes/post_pass.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/camera_path.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume.hpp"
#include "node/scene/volume_data.hpp"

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
    const gl::Limits l = gl::queryLimits(i);
    char buffer[1536];
    std::snprintf(
        buffer, sizeof buffer,
        "rank %d/%d  local rank %d  EGL %s%s  GL vendor: %s | renderer: %s | version: %s\n"
        "  limits: 2D textures %d, 3D textures %d, framebuffer %d×%d, viewport %d×%d; "
        "memory: %s",
        world.rank(), world.size(), local, i.platform.c_str(),
        i.deviceIndex >= 0
            ? (" " + std::to_string(i.deviceIndex) + "/" + std::to_string(i.deviceCount)).c_str()
            : "",
        i.vendor.c_str(), i.renderer.c_str(), i.version.c_str(), l.maxTexture2D, l.maxTexture3D,
        l.maxFramebufferWidth, l.maxFramebufferHeight, l.maxViewportWidth, l.maxViewportHeight,
        l.memory < 0 ? "not reported"
                     : (formatBytes(l.memory) + " available" +
                        (l.memoryTotal > 0 ? " of " + formatBytes(l.memoryTotal) : "") + " (" +
                        l.memorySource + ")")
                           .c_str());
    return std::string(buffer);
  });
  const auto lines = world.gather(line, 0);
  for (const auto& l : lines) std::cout << l << "\n";
  std::cout.flush();
  return kExitOk;
}

// Where frame `index` of a sequence of `frames` goes: OUT.exr itself for a still, OUT.0007.exr
// (and OUT.0007.png) in a sequence.
std::string framePath(const std::string& exr, int index, int frames) {
  if (frames == 1) return exr;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, ".%04d", index);
  const std::filesystem::path p(exr);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

std::string vec3Text(const glm::vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "[%g, %g, %g]", v.x, v.y, v.z);
  return text;
}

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
  if (!options.mode.empty()) options.sets.push_back("render.mode=" + options.mode);
  if (!options.strategy.empty()) options.sets.push_back("compositor.strategy=" + options.strategy);
  const Config config = loadConfig(world, options.config, options.sets, [&] {
    checkOutputPath(options.output);
    if (!options.stats.empty()) {
      const std::filesystem::path dir = std::filesystem::path(options.stats).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw InputError(options.stats + ": the stats folder '" + dir.string() +
                         "' does not exist");
    }
  });
  const int frames = config.sequence.frames;

  // Phase 2: the scene on every rank.
  Scene scene = mpi::collectively(world, [&] {
    // The compositing plan must fit the rank count (radix-k factors): bad input, found now.
    if (config.render.mode == RenderMode::kBricks)
      (void)compositor::planComposite(world.size(), config.compositor, 0);
    return buildScene(config);
  });
  // The volume's box from the file's metadata (or the procedural's settings), on every rank: a bad
  // file is found by all of them. It joins the scene's bounds (the sun's projection, the bricks).
  const bool bricks = config.render.mode == RenderMode::kBricks;
  std::optional<VolumeExtent> extent;
  if (config.volume.enabled()) {
    extent = mpi::collectively(world, [&] { return volumeExtent(config.volume); });
    scene.bounds.extend(extent->bounds);
  }
  // Brick mode: every rank keeps only its brick's triangles (the whole scene's bounds stay) and
  // its brick's block of the volume.
  const decomp::KdTree tree =
      brickTree(scene, bricks ? world.size() : 1, extent ? &extent->bounds : nullptr);
  const Scene mine = bricks ? brickScene(scene, tree, world.rank()) : Scene();
  const Scene& drawn = bricks ? mine : scene;
  const Bounds brick = brickBounds(tree, world.rank());
  spdlog::info("{}: {}×{} pixels, {} objects, {} triangles, {} rank(s), mode {}{}", configName,
               config.image.width, config.image.height, config.objects.size(),
               scene.triangleCount(), world.size(), kRenderModes.name(config.render.mode),
               frames > 1 ? ", " + std::to_string(frames) + " frames" : std::string());

  // Phase 3: the GL context on every rank; its limits and each node's memory checked before
  // anything large is allocated.
  const int local = localRankOf(world);
  std::unique_ptr<gl::EglContext> context;
  mpi::collectively(world, [&] {
    context =
        std::make_unique<gl::EglContext>(gl::ContextOptions{local, options.verbose || kDebugBuild});
  });
  const gl::ContextInfo& glInfo = context->info();
  spdlog::info("GL: {} ({}, EGL {})", glInfo.renderer, glInfo.version, glInfo.platform);
  const gl::Limits limits = queryLimits(glInfo);
  // A band of the frame in brick mode (its halo aside), a tile in tile mode.
  const Region region = bricks ? Region{0, 0, config.image.width,
                                        (config.image.height + world.size() - 1) / world.size()}
                               : decomp::tileRegions(world.size(), config.image.width,
                                                     config.image.height)[world.rank()];
  const glm::ivec3 voxels =
      extent ? blockVoxels(*extent, bricks ? &brick : nullptr) : glm::ivec3(0);
  // A sequence's files are written behind the next frame, on a thread of rank 0's own, where the
  // CPU has room for it: not on a software GL, whose rendering already takes every core (on the
  // 2-core VM the frame took 1121–1277 ms with it against 664–877 ms without, for the same total).
  const bool writeBehind =
      frames > 1 && (config.sequence.writeBehind == WriteBehind::kOn ||
                     (config.sequence.writeBehind == WriteBehind::kAuto && !limits.software));
  const int downsample = checkResources(
      world, glInfo, limits, config,
      frameMemory(config, region, bricks, isRoot, drawn.triangleCount(), writeBehind), voxels);

  // Phase 4: this rank's block of the volume.
  std::optional<VolumeData> volume;
  if (extent) {
    volume = mpi::collectively(world, [&] {
      return volumeData(config.volume, *extent, bricks ? &brick : nullptr, world.rank(),
                        downsample);
    });
    if (downsample > 1 && isRoot)
      spdlog::warn(
          "volume: downsampled by {} to voxel size {} (the block of {}×{}×{} voxels "
          "exceeds GL_MAX_3D_TEXTURE_SIZE {} or its share of the memory)",
          downsample, volume->block.voxelSize, voxels.x, voxels.y, voxels.z, limits.maxTexture3D);
    spdlog::info("volume: {} voxels in this rank's block ({}×{}×{}), sampler {}",
                 volume->block.values.size(), volume->block.size.x, volume->block.size.y,
                 volume->block.size.z, kFreePathSamplers.name(config.volume.sampler));
  }

  // Phase 5: programs and GPU resources, once for all frames.
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<PostPass> post;
  mpi::collectively(world, [&] {
    renderer = std::make_unique<Renderer>(config, drawn, scene.bounds, volume ? &*volume : nullptr);
    // Post-processing on the gathered frame, on the root (node/passes/post_pass.hpp says why).
    if (isRoot)
      post = std::make_unique<PostPass>(config.bloom, config.tonemap, config.image.width,
                                        config.image.height, config.dof, config.camera.fovYDegrees);
  });
  // Brick mode's fragments in the node's shared memory: partners on a node composite them in
  // place (compositor/frame_memory). Room for a G-buffer and a volume fragment; the composited
  // G-buffer band stays in it while the volume is rendered.
  std::unique_ptr<compositor::FrameMemory> fragmentMemory;
  if (bricks && world.size() > 1 && config.compositor.sharedMemory)
    mpi::collectively(world, [&] {
      const std::size_t pixels = static_cast<std::size_t>(config.image.width) * config.image.height;
      const std::size_t bytes =
          pixels * (gbufferLayout().pixelBytes() + (volume ? volumeLayout().pixelBytes() : 0)) +
          2 * 64;
      try {
        fragmentMemory = std::make_unique<compositor::FrameMemory>(world, bytes);
      } catch (const std::exception& e) {
        throw InternalError(fmt::format(
            "compositor.shared_memory: {:.1f} MB of node shared memory a rank could not be "
            "allocated ({}); set compositor.shared_memory = false to composite by messages only",
            bytes / 1e6, e.what()));
      }
      renderer->setFragmentMemory(fragmentMemory.get());
    });
  // Tile mode's medium: ranks take its chunks as they become free (mpi/work_counter).
  std::unique_ptr<mpi::WorkCounter> deal;
  if (!bricks && volume && world.size() > 1)
    mpi::collectively(world, [&] { deal = std::make_unique<mpi::WorkCounter>(world); });
  Progress progress(isRoot && !options.quiet);
  if (isRoot)
    renderer->setProgress([&](const std::string& pass) { progress.passDone(pass); },
                          [&](int done, int total) { progress.volumeSamples(done, total); });
  const double setupMs = msSince(start);

  // Phase 6: the frames. A failure while rendering may be one rank's alone: it aborts the job
  // (main). Writing is a collective phase: every rank learns whether it worked.
  const std::vector<std::pair<std::string, std::string>> jobAttributes = {
      {"clusterlight/config", config.resolved.dump()},
      {"clusterlight/ranks", std::to_string(world.size())},
      {"clusterlight/mode", kRenderModes.name(config.render.mode)},
      {"clusterlight/samples",
       "ao " + std::to_string(config.ao.samples) +
           (config.volume.enabled() ? ", volume " + std::to_string(config.volume.samples) : "")},
      {"clusterlight/seed", std::to_string(config.volume.seed)},
      {"clusterlight/revision", CLUSTERLIGHT_REVISION},
      {"clusterlight/version", CLUSTERLIGHT_VERSION}};
  Config current = config;
  std::vector<FrameRecord> records;
  BackgroundWriter writer;  // rank 0's: a frame's files are written while the next renders
  for (int f = 0; f < frames; ++f) {
    current.camera = cameraAt(config.camera, config.sequence, f);
    renderer->setCamera(current.camera);
    progress.frameStarted(f, frames);
    const auto frameStart = std::chrono::steady_clock::now();
    FrameResult frame = bricks ? renderBrickFrame(world, *renderer, current, tree)
                               : renderFrame(world, *renderer, current, 0, deal.get());
    FrameRecord record;
    record.wallMs = msSince(frameStart);
    const std::string exr = framePath(options.output, f, frames);
    mpi::collectively(world, [&] {
      if (!isRoot) return;
      auto attributes = jobAttributes;
      attributes.emplace_back("clusterlight/strategy",
                              frame.compositePlan.empty() ? "none" : frame.compositePlan);
      attributes.emplace_back("clusterlight/frame",
                              std::to_string(f) + "/" + std::to_string(frames));
      attributes.emplace_back("clusterlight/camera",
                              "position " + vec3Text(current.camera.position) + ", look_at " +
                                  vec3Text(current.camera.lookAt));
      const auto postStart = std::chrono::steady_clock::now();
      post->setFieldOfView(current.camera.fovYDegrees);
      compositor::Image display = post->run(frame.image, frame.logAverage);
      record.postMs = msSince(postStart);
      // One frame's files in flight at a time: the previous frame's must be written (and their
      // failure, if any, ends the job here, on every rank) before this frame's start. Not
      // writing behind, this frame's own files are waited for.
      const auto waitStart = std::chrono::steady_clock::now();
      const double previous = writer.wait();
      if (previous >= 0.0) records.back().writeMs = previous;
      writer.start([image = std::move(frame.image), display = std::move(display),
                    files = OutputFiles{exr, pngPathFor(exr)}, attributes = std::move(attributes)] {
        writeOutputs(image, files, &display, attributes);
      });
      if (!writeBehind) record.writeMs = writer.wait();
      record.writeWaitMs = msSince(waitStart);
    });
    frame.image = compositor::Image();  // handed to the writer: the record keeps the figures
    record.result = std::move(frame);
    records.push_back(std::move(record));
    progress.frameDone();
  }

  // The last frame's files.
  mpi::collectively(world, [&] {
    if (!isRoot) return;
    const double last = writer.wait();
    if (last >= 0.0) records.back().writeMs = last;
  });

  const double totalMs = msSince(start);
  const nlohmann::ordered_json stats =
      gatherStats(world, rankStats(world, local, glInfo, records, drawn.triangleCount()), records,
                  config, scene.triangleCount(), setupMs, totalMs);
  if (!options.stats.empty())
    mpi::collectively(world, [&] {
      if (isRoot) writeTextFile(options.stats, stats.dump(2) + "\n");
    });

  if (isRoot && !options.quiet) {
    if (frames == 1)
      std::printf("wrote %s and %s (%d×%d, %d rank%s, %s mode)\n", options.output.c_str(),
                  pngPathFor(options.output).c_str(), config.image.width, config.image.height,
                  world.size(), world.size() == 1 ? "" : "s",
                  kRenderModes.name(config.render.mode).c_str());
    else
      std::printf("wrote %s … %s and their PNGs (%d frames, %d×%d, %d rank%s, %s mode)\n",
                  framePath(options.output, 0, frames).c_str(),
                  framePath(options.output, frames - 1, frames).c_str(), frames, config.image.width,
                  config.image.height, world.size(), world.size() == 1 ? "" : "s",
                  kRenderModes.name(config.render.mode).c_str());
    printPassTable(stats);
    std::printf("%-12s %12.2f  (launch to written files, on rank 0)\n", "total", totalMs);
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
