#include "node/app/reference_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "compositor/gather.hpp"
#include "decomp/tile_grid.hpp"
#include "mpi/error_policy.hpp"
#include "node/app/config_file.hpp"
#include "node/app/output.hpp"
#include "node/gl/egl_context.hpp"
#include "node/reference/ao_reference.hpp"
#include "node/reference/embree_scene.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/scene.hpp"

namespace cl {

int runReferenceAo(const mpi::Communicator& world, ReferenceOptions options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.output.empty()) {
    const std::string stem =
        options.config.empty() ? "default" : std::filesystem::path(options.config).stem().string();
    options.output = "out/" + stem + ".ao-reference.exr";
  }
  if (!(options.error > 0.0 && options.error < 1.0))
    mpi::agree(world, mpi::Failure{kExitBadInput, "--error: must be in (0, 1)"});
  if (options.maxRays < 64)
    mpi::agree(world, mpi::Failure{kExitBadInput, "--max-rays: must be at least 64"});
  const Config config =
      loadConfig(world, options.config, options.sets, [&] { checkOutputPath(options.output); });
  const Scene scene = mpi::collectively(world, [&] { return buildScene(config); });

  // The G-buffer the screen-space pass would see, full frame, on every rank.
  const mpi::Communicator node = world.splitShared();
  compositor::Fragment gbuffer;
  std::unique_ptr<EmbreeScene> rays;
  mpi::collectively(world, [&] {
    gl::EglContext context({node.rank(), false});
    Renderer renderer(config, scene, scene.bounds);
    gbuffer = renderer.renderGBufferFragment();
    rays = std::make_unique<EmbreeScene>(scene);
  });

  const Region tile =
      decomp::tileRegions(world.size(), config.image.width, config.image.height)[world.rank()];
  AoReferenceSettings settings;
  settings.targetError = options.error;
  settings.maxRays = options.maxRays;
  settings.minRays = std::min(settings.minRays, settings.maxRays);
  settings.threads =
      std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / node.size());
  const compositor::Image part = referenceAo(config, *rays, gbuffer, tile, settings);
  const compositor::Image image =
      compositor::gatherRegions(world, part, tile, config.image.width, config.image.height, 0);

  mpi::collectively(world, [&] {
    if (world.rank() != 0) return;
    const std::vector<std::pair<std::string, std::string>> attributes = {
        {"clusterlight/config", config.resolved.dump()},
        {"clusterlight/reference", "ao"},
        {"clusterlight/target_error", std::to_string(options.error)},
        {"clusterlight/max_rays", std::to_string(options.maxRays)}};
    writeOutputs(image, OutputFiles{options.output, ""}, nullptr, attributes);
  });
  if (world.rank() == 0 && !options.quiet) {
    double rayCount = 0.0, worst = 0.0;
    const int raysChannel = image.channelIndex("rays"),
              errorChannel = image.channelIndex("ao.error");
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        rayCount += image.row(y)[x * image.channelCount() + raysChannel];
        worst = std::max(
            worst, static_cast<double>(image.row(y)[x * image.channelCount() + errorChannel]));
      }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "wrote %s (%d×%d): %.0f rays per pixel on average, worst 95%% half-width of O %.4f, "
        "%.1f s, %.2f Mrays/s\n",
        options.output.c_str(), image.width(), image.height(),
        rayCount / (static_cast<double>(image.width()) * image.height()), worst, seconds,
        rayCount / seconds * 1e-6);
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace cl
