#include "node/app/cli.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "mpi/error_policy.hpp"
#include "node/app/logging.hpp"
#include "node/app/reference_command.hpp"
#include "node/app/render_command.hpp"
#include "node/app/resources.hpp"
#include "node/gl/egl_context.hpp"
#include "node/gl/limits.hpp"

namespace cl {

namespace {

int runInfo(const mpi::Communicator& world) {
  const int local = world.splitShared().rank();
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

}  // namespace

int runCli(const mpi::Communicator& world, int argc, char** argv) {
  RenderOptions options;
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
