// bench/frame_bench: the default scene's frame at several image sizes on every rank of the job, per
// pass (median of the repetitions, slowest rank), and the gather beside the bound that the same run
// measures: MPI point-to-point bandwidth between rank 1 and rank 0 for a message of the same size.
//   mpirun -n 2 build/bench/frame_bench [repetitions] [KEY=VALUE...]
// Each KEY=VALUE changes the embedded scene's config (as `render --set`: volume.type="none",
// ao.second_layer=false, ...).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "bench/measure.hpp"
#include "core/host_memory.hpp"
#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"
#include "node/config/config.hpp"
#include "node/frame/tile_frame.hpp"
#include "node/gl/egl_context.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume_data.hpp"

using cl::bench::median;
using cl::bench::pointToPointSeconds;

int main(int argc, char** argv) {
  cl::retainFreedMemory();
  cl::mpi::Environment environment(argc, argv);
  const cl::mpi::Communicator world = cl::mpi::Communicator::world();
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::vector<std::string> changes(argv + std::min(argc, 2), argv + argc);
  cl::gl::EglContext context({world.splitShared().rank(), false});
  if (world.rank() == 0)
    std::printf("frame_bench: %d rank(s), GL %s, %d repetitions, median of the slowest rank\n\n",
                world.size(), context.info().renderer.c_str(), repetitions);
  if (world.rank() == 0 && !changes.empty()) {
    std::printf("config changed:");
    for (const std::string& c : changes) std::printf(" %s", c.c_str());
    std::printf("\n\n");
  }

  const std::pair<int, int> sizes[] = {{320, 180}, {800, 450}, {1920, 1080}};
  bool header = false;
  for (auto [w, h] : sizes) {
    std::vector<std::string> overrides{"image.width=" + std::to_string(w),
                                       "image.height=" + std::to_string(h)};
    overrides.insert(overrides.end(), changes.begin(), changes.end());
    const cl::Config config =
        cl::parseConfig(cl::defaultConfigText(), cl::kDefaultConfigName, overrides);
    // The scene and its cloud, all of it on every rank (tile mode).
    cl::Scene scene = cl::buildScene(config);
    const auto volume = cl::wholeVolume(config.volume, scene);
    cl::Renderer renderer(config, scene, scene.bounds, volume ? &*volume : nullptr);
    std::map<std::string, std::vector<double>> times;
    std::vector<std::string> order;
    std::uint64_t bytes = 0;
    // The medium's chunks taken from a counter, as the CLI does in tile mode.
    std::unique_ptr<cl::mpi::WorkCounter> deal;
    if (volume && world.size() > 1) deal = std::make_unique<cl::mpi::WorkCounter>(world);
    (void)cl::renderFrame(world, renderer, config, 0, deal.get());  // warm-up: JIT, first touch
    for (int r = 0; r < repetitions; ++r) {
      world.barrier();
      const cl::FrameResult frame = cl::renderFrame(world, renderer, config, 0, deal.get());
      bytes = frame.bytesSent;
      for (const auto& p : frame.passes) {
        if (!times.count(p.name)) order.push_back(p.name);
        times[p.name].push_back(world.allreduce(p.milliseconds, cl::mpi::ReduceOp::kMax));
      }
    }
    const std::uint64_t gatherBytes = world.allreduce(bytes, cl::mpi::ReduceOp::kMax);
    const double bound = pointToPointSeconds(world, gatherBytes) * 1e3;
    if (world.rank() != 0) continue;
    if (!header) {
      std::printf("| image | ");
      for (const auto& n : order) std::printf("%s ms | ", n.c_str());
      std::printf("frame ms | bytes sent by a rank | p2p ms for those bytes |\n|---|");
      for (std::size_t i = 0; i < order.size() + 3; ++i) std::printf("---|");
      std::printf("\n");
      header = true;
    }
    double total = 0.0;
    std::printf("| %d×%d | ", w, h);
    for (const auto& n : order) {
      const double m = median(times[n]);
      total += m;
      std::printf("%.1f | ", m);
    }
    std::printf("%.1f | %llu | %.1f |\n", total, static_cast<unsigned long long>(gatherBytes),
                bound);
  }
  return 0;
}
