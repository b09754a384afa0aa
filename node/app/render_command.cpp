#include "node/app/render_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "clusterlight_revision.hpp"
#include "compositor/frame_memory.hpp"
#include "decomp/tile_grid.hpp"
#include "mpi/error_policy.hpp"
#include "mpi/work_counter.hpp"
#include "node/app/background_writer.hpp"
#include "node/app/config_file.hpp"
#include "node/app/output.hpp"
#include "node/app/progress.hpp"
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

// What set-up builds once for all frames. Members are destroyed in reverse order: the GPU
// resources before the GL context.
struct RenderJob {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  bool isRoot = false;
  std::string configName;
  Config config;
  Scene scene;
  bool bricks = false;
  std::optional<VolumeExtent> extent;
  decomp::KdTree tree;
  Scene mine;  // brick mode: this rank's brick of the scene
  Bounds brick;
  int local = 0;  // rank on the node
  std::unique_ptr<gl::EglContext> context;
  gl::Limits limits;
  bool writeBehind = false;
  std::optional<VolumeData> volume;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<PostPass> post;
  std::unique_ptr<compositor::FrameMemory> fragmentMemory;
  std::unique_ptr<mpi::WorkCounter> deal;
  double setupMs = 0.0;

  [[nodiscard]] const Scene& drawn() const { return bricks ? mine : scene; }
  [[nodiscard]] int frames() const { return config.sequence.frames; }
};

std::string vec3Text(const glm::vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "[%g, %g, %g]", v.x, v.y, v.z);
  return text;
}

// The root checks the output paths and reads the config; every rank parses the text.
void readConfig(const mpi::Communicator& world, RenderOptions& options, RenderJob& job) {
  job.configName = options.config.empty() ? kDefaultConfigName : options.config;
  if (options.output.empty()) {
    const std::string stem =
        options.config.empty() ? "default" : std::filesystem::path(options.config).stem().string();
    options.output = "out/" + stem + ".exr";
  }
  if (!options.mode.empty()) options.sets.push_back("render.mode=" + options.mode);
  if (!options.strategy.empty()) options.sets.push_back("compositor.strategy=" + options.strategy);
  job.config = loadConfig(world, options.config, options.sets, [&] {
    checkOutputPath(options.output);
    if (!options.stats.empty()) {
      const std::filesystem::path dir = std::filesystem::path(options.stats).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw InputError(options.stats + ": the stats folder '" + dir.string() +
                         "' does not exist");
    }
  });
}

// The scene on every rank; in brick mode each keeps its brick's triangles and volume block.
void buildJobScene(const mpi::Communicator& world, RenderJob& job) {
  const Config& config = job.config;
  job.scene = mpi::collectively(world, [&] {
    // The compositing plan must fit the rank count (radix-k factors): bad input, found now.
    if (config.render.mode == RenderMode::kBricks)
      (void)compositor::planComposite(world.size(), config.compositor, 0);
    return buildScene(config);
  });
  // The volume's box from the file's metadata (or the procedural's settings), on every rank: a bad
  // file is found by all of them. It joins the scene's bounds (the sun's projection, the bricks).
  job.bricks = config.render.mode == RenderMode::kBricks;
  if (config.volume.enabled()) {
    job.extent = mpi::collectively(world, [&] { return volumeExtent(config.volume); });
    job.scene.bounds.extend(job.extent->bounds);
  }
  // Brick mode: every rank keeps only its brick's triangles (the whole scene's bounds stay) and
  // its brick's block of the volume.
  job.tree = brickTree(job.scene, job.bricks ? world.size() : 1,
                       job.extent ? &job.extent->bounds : nullptr, config.render.brickBalance);
  if (job.bricks) job.mine = brickScene(job.scene, job.tree, world.rank());
  job.brick = brickBounds(job.tree, world.rank());
  spdlog::info("{}: {}×{} pixels, {} objects, {} triangles, {} rank(s), mode {}{}", job.configName,
               config.image.width, config.image.height, config.objects.size(),
               job.scene.triangleCount(), world.size(), kRenderModes.name(config.render.mode),
               job.frames() > 1 ? ", " + std::to_string(job.frames()) + " frames" : std::string());
}

// The GL context on every rank; its limits and each node's memory checked before anything large is
// allocated; then this rank's block of the volume. Returns the volume's downsampling factor.
void openContextAndVolume(const mpi::Communicator& world, const RenderOptions& options,
                          RenderJob& job) {
  const Config& config = job.config;
  job.local = world.splitShared().rank();
  mpi::collectively(world, [&] {
    job.context = std::make_unique<gl::EglContext>(
        gl::ContextOptions{job.local, options.verbose || kDebugBuild});
  });
  const gl::ContextInfo& glInfo = job.context->info();
  spdlog::info("GL: {} ({}, EGL {})", glInfo.renderer, glInfo.version, glInfo.platform);
  job.limits = queryLimits(glInfo);
  // A band of the frame in brick mode (its halo aside), a tile in tile mode.
  const Region region = job.bricks ? Region{0, 0, config.image.width,
                                            (config.image.height + world.size() - 1) / world.size()}
                                   : decomp::tileRegions(world.size(), config.image.width,
                                                         config.image.height)[world.rank()];
  const glm::ivec3 voxels =
      job.extent ? blockVoxels(*job.extent, job.bricks ? &job.brick : nullptr) : glm::ivec3(0);
  // A sequence's files are written behind the next frame, on a thread of rank 0's own, where the
  // CPU has room for it: not on a software GL, whose rendering already takes every core
  // (docs/design.md, sequences).
  job.writeBehind = job.frames() > 1 &&
                    (config.sequence.writeBehind == WriteBehind::kOn ||
                     (config.sequence.writeBehind == WriteBehind::kAuto && !job.limits.software));
  const int downsample = checkResources(world, glInfo, job.limits, config,
                                        frameMemory(config, region, job.bricks, job.isRoot,
                                                    job.drawn().triangleCount(), job.writeBehind),
                                        voxels);
  if (!job.extent) return;
  job.volume = mpi::collectively(world, [&] {
    return volumeData(config.volume, *job.extent, job.bricks ? &job.brick : nullptr, world.rank(),
                      downsample);
  });
  if (downsample > 1 && job.isRoot)
    spdlog::warn(
        "volume: downsampled by {} to voxel size {} (the block of {}×{}×{} voxels "
        "exceeds GL_MAX_3D_TEXTURE_SIZE {} or its share of the memory)",
        downsample, job.volume->block.voxelSize, voxels.x, voxels.y, voxels.z,
        job.limits.maxTexture3D);
  spdlog::info("volume: {} voxels in this rank's block ({}×{}×{}), sampler {}",
               job.volume->block.values.size(), job.volume->block.size.x, job.volume->block.size.y,
               job.volume->block.size.z, kFreePathSamplers.name(config.volume.sampler));
}

// Programs and GPU resources, once for all frames; brick mode's fragment memory, tile mode's
// shared work counter.
void createRenderer(const mpi::Communicator& world, RenderJob& job) {
  const Config& config = job.config;
  mpi::collectively(world, [&] {
    job.renderer = std::make_unique<Renderer>(config, job.drawn(), job.scene.bounds,
                                              job.volume ? &*job.volume : nullptr);
    // Brick mode's path forwarding: its programs and buffers, as tile mode's volume pass's.
    if (job.bricks && job.volume && config.volume.brickScattering == BrickScattering::kForward)
      job.renderer->prepareForwarding(job.tree, world.rank());
    // Post-processing on the gathered frame, on the root (node/passes/post_pass.hpp says why).
    if (job.isRoot)
      job.post =
          std::make_unique<PostPass>(config.bloom, config.tonemap, config.image.width,
                                     config.image.height, config.dof, config.camera.fovYDegrees);
  });
  // Brick mode's fragments in the node's shared memory: partners on a node composite them in
  // place (compositor/frame_memory). Room for a G-buffer and a volume fragment; the composited
  // G-buffer band stays in it while the volume is rendered.
  if (job.bricks && world.size() > 1 && config.compositor.sharedMemory)
    mpi::collectively(world, [&] {
      const std::size_t pixels = static_cast<std::size_t>(config.image.width) * config.image.height;
      const std::size_t bytes =
          pixels * (gbufferLayout().pixelBytes() + (job.volume ? volumeLayout().pixelBytes() : 0)) +
          2 * 64;
      try {
        job.fragmentMemory = std::make_unique<compositor::FrameMemory>(world, bytes);
      } catch (const std::exception& e) {
        throw EnvironmentError(fmt::format(
            "compositor.shared_memory: {:.1f} MB of node shared memory a rank could not be "
            "allocated ({}); set compositor.shared_memory = false to composite by messages only",
            bytes / 1e6, e.what()));
      }
      job.renderer->setFragmentMemory(job.fragmentMemory.get());
    });
  // Tile mode's medium: ranks take its chunks as they become free (mpi/work_counter).
  if (!job.bricks && job.volume && world.size() > 1)
    mpi::collectively(world, [&] { job.deal = std::make_unique<mpi::WorkCounter>(world); });
}

// Attributes every frame's EXR carries.
std::vector<std::pair<std::string, std::string>> jobAttributes(const mpi::Communicator& world,
                                                               const Config& config) {
  return {
      {"clusterlight/config", config.resolved.dump()},
      {"clusterlight/ranks", std::to_string(world.size())},
      {"clusterlight/mode", kRenderModes.name(config.render.mode)},
      {"clusterlight/samples",
       "ao " + std::to_string(config.ao.samples) +
           (config.volume.enabled() ? ", volume " + std::to_string(config.volume.samples) : "")},
      {"clusterlight/seed", std::to_string(config.volume.seed)},
      {"clusterlight/revision", CLUSTERLIGHT_REVISION},
      {"clusterlight/version", CLUSTERLIGHT_VERSION}};
}

// Writing is a collective phase: every rank learns whether it worked. On the root: post-processing,
// then the frame's files handed to the writer — one frame's files in flight at a time, so the
// previous frame's must be written (and their failure, if any, ends the job here, on every rank)
// before this frame's start. Not writing behind, this frame's own files are waited for.
void writeFrame(const mpi::Communicator& world, RenderJob& job, BackgroundWriter& writer,
                std::vector<std::pair<std::string, std::string>> attributes,
                const CameraSettings& camera, int f, const std::string& exr, FrameResult& frame,
                FrameRecord& record, std::vector<FrameRecord>& records) {
  mpi::collectively(world, [&] {
    if (!job.isRoot) return;
    attributes.emplace_back("clusterlight/strategy",
                            frame.compositePlan.empty() ? "none" : frame.compositePlan);
    attributes.emplace_back("clusterlight/frame",
                            std::to_string(f) + "/" + std::to_string(job.frames()));
    attributes.emplace_back("clusterlight/camera", "position " + vec3Text(camera.position) +
                                                       ", look_at " + vec3Text(camera.lookAt));
    const auto postStart = std::chrono::steady_clock::now();
    job.post->setFieldOfView(camera.fovYDegrees);
    compositor::Image display = job.post->run(frame.image, frame.logAverage);
    record.postMs = msSince(postStart);
    const auto waitStart = std::chrono::steady_clock::now();
    const double previous = writer.wait();
    if (previous >= 0.0) records.back().writeMs = previous;
    writer.start([image = std::move(frame.image), display = std::move(display),
                  files = OutputFiles{exr, pngPathFor(exr)}, attributes = std::move(attributes)] {
      writeOutputs(image, files, &display, attributes);
    });
    if (!job.writeBehind) record.writeMs = writer.wait();
    record.writeWaitMs = msSince(waitStart);
  });
}

// The frames. A failure while rendering may be one rank's alone: it aborts the job (main).
std::vector<FrameRecord> renderSequence(const mpi::Communicator& world,
                                        const RenderOptions& options, RenderJob& job,
                                        Progress& progress) {
  const auto attributes = jobAttributes(world, job.config);
  Config current = job.config;
  std::vector<FrameRecord> records;
  BackgroundWriter writer;  // rank 0's: a frame's files are written while the next renders
  const int frames = job.frames();
  for (int f = 0; f < frames; ++f) {
    current.camera = cameraAt(job.config.camera, job.config.sequence, f);
    job.renderer->setCamera(current.camera);
    progress.frameStarted(f, frames);
    const auto frameStart = std::chrono::steady_clock::now();
    const ForwardProgress rounds = [&](int round, std::uint64_t launched, std::uint64_t total,
                                       std::uint64_t flying) {
      if (job.isRoot) progress.forwardRound(round, launched, total, flying);
    };
    FrameResult frame = job.bricks
                            ? renderBrickFrame(world, *job.renderer, current, job.tree, 0, rounds)
                            : renderFrame(world, *job.renderer, current, 0, job.deal.get());
    FrameRecord record;
    record.wallMs = msSince(frameStart);
    writeFrame(world, job, writer, attributes, current.camera, f,
               framePath(options.output, f, frames), frame, record, records);
    frame.image = compositor::Image();  // handed to the writer: the record keeps the figures
    record.result = std::move(frame);
    records.push_back(std::move(record));
    progress.frameDone();
  }
  // The last frame's files.
  mpi::collectively(world, [&] {
    if (!job.isRoot) return;
    const double last = writer.wait();
    if (last >= 0.0) records.back().writeMs = last;
  });
  return records;
}

// The stats JSON (gathered from every rank) and, on the root, what was written and the pass table.
void report(const mpi::Communicator& world, const RenderOptions& options, const RenderJob& job,
            const std::vector<FrameRecord>& records) {
  const Config& config = job.config;
  const int frames = job.frames();
  const double totalMs = msSince(job.start);
  nlohmann::ordered_json mine =
      rankStats(world, job.local, job.context->info(), records, job.drawn().triangleCount());
  if (job.volume) {
    // This rank's block (ghost layer included), for the memory figures of brick mode.
    const glm::ivec3 size = job.volume->block.size;
    mine["volume"]["block_voxels"] = job.volume->block.values.size();
    mine["volume"]["block_size"] = {size.x, size.y, size.z};
  }
  const nlohmann::ordered_json stats =
      gatherStats(world, mine, records, config, job.scene.triangleCount(), job.setupMs, totalMs);
  if (!options.stats.empty())
    mpi::collectively(world, [&] {
      if (job.isRoot) writeTextFile(options.stats, stats.dump(2) + "\n");
    });
  if (!job.isRoot || options.quiet) return;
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

}  // namespace

std::string framePath(const std::string& exr, int index, int frames) {
  if (frames == 1) return exr;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, ".%04d", index);
  const std::filesystem::path p(exr);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

int runRender(const mpi::Communicator& world, RenderOptions options) {
  RenderJob job;
  job.isRoot = world.rank() == 0;
  readConfig(world, options, job);
  buildJobScene(world, job);
  openContextAndVolume(world, options, job);
  createRenderer(world, job);
  Progress progress(job.isRoot && !options.quiet);
  if (job.isRoot)
    job.renderer->setProgress([&](const std::string& pass) { progress.passDone(pass); },
                              [&](int done, int total) { progress.volumeSamples(done, total); });
  job.setupMs = msSince(job.start);
  const std::vector<FrameRecord> records = renderSequence(world, options, job, progress);
  report(world, options, job, records);
  return kExitOk;
}

}  // namespace cl
