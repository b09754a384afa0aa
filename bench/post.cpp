// bench/post: (1) the bloom's Gaussian and the depth of field's disk gather (thesis 1.1) on the
// default scene's HDR colour at 800×450 for σ ∈ {2, 4, 8, 16, 32}: full kernel, linear sampling and
// importance-sampled taps — texel fetches per pixel (both passes), time and RMSE against the full
// kernel; importance sampling also with M ∈ {4 … 128} taps for the plot of error against fetches
// (OUT/post_filters.png). (2) the light-shaft pass (thesis 1.2) on the default scene at 800×450 —
// march steps × interleave pattern, with and without the geometry-aware gather — against the dense
// march it approximates (1024 steps, no interleaving): RMSE of the scatter AOV, shadow-map fetches
// per pixel and the pass's time (median of 3 after a warm-up; ends with glFinish). Ambient
// occlusion is off so the timing is the shafts' alone. Writes OUT/post_shafts.csv and, with
// gnuplot, OUT/post_shafts.png.
//   build/bench/post [OUT folder]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/measure.hpp"
#include "core/host_memory.hpp"
#include "mpi/environment.hpp"
#include "node/config/config.hpp"
#include "node/gl/egl_context.hpp"
#include "node/passes/post_pass.hpp"
#include "node/reference/image_metrics.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/scene.hpp"

namespace {

using namespace cl;

struct Run {
  compositor::Image image;
  double ms = 0.0;
};

// Median of 3 timed calls, each started after glFinish (the calls end in a read-back).
template <class F>
double medianOf3Ms(F&& call) {
  std::vector<double> ms;
  for (int r = 0; r < 3; ++r) {
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    call();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return bench::median(ms);
}

Run render(const Scene& scene, const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"ao.method=\"off\""};
  all.insert(all.end(), sets.begin(), sets.end());
  const Config config = parseConfig(defaultConfigText(), kDefaultConfigName, all);
  Renderer renderer(config, scene, scene.bounds);
  const Region frame{0, 0, config.image.width, config.image.height};
  (void)renderer.render(frame);
  std::vector<double> ms;
  Run run;
  for (int r = 0; r < 3; ++r) {
    RegionResult result = renderer.render(frame);
    for (const auto& p : result.passes)
      if (p.name == "scatter") ms.push_back(p.milliseconds);
    run.image = std::move(result.image);
  }
  run.ms = bench::median(ms);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  retainFreedMemory();
  mpi::Environment environment(argc, argv);
  const std::string out = argc > 1 ? argv[1] : "out/post";
  std::filesystem::create_directories(out);
  gl::EglContext context({0, false});
  const Config base = parseConfig(defaultConfigText(), kDefaultConfigName);
  const Scene scene = buildScene(base);
  std::printf("post: default scene %d×%d, GL %s\n\n", base.image.width, base.image.height,
              context.info().renderer.c_str());
  // (1) Filters.
  {
    const compositor::Image colour = render(scene, {}).image;
    auto blurTimed = [&](float sigma, FilterMethod method, int taps, compositor::Image& out) {
      BloomSettings bloom;
      bloom.sigma = sigma;
      bloom.method = method;
      bloom.taps = taps;
      PostPass pass(bloom, TonemapSettings{}, colour.width(), colour.height());
      (void)pass.blur(colour);
      const double ms = medianOf3Ms([&] { out = pass.blur(colour); });
      return std::pair{2 * pass.kernel().fetches, ms};
    };
    std::printf(
        "| σ | method | taps M | fetches/px (2 passes) | blur ms (upload + 2 passes + read) "
        "| RMSE vs full |\n|---|---|---|---|---|---|\n");
    std::ofstream csv(out + "/post_filters.csv");
    csv << "sigma,method,taps,fetches,ms,rmse\n";
    for (float sigma : {2.0f, 4.0f, 8.0f, 16.0f, 32.0f}) {
      compositor::Image full, image;
      const auto [fullFetches, fullMs] = blurTimed(sigma, FilterMethod::kFull, 0, full);
      auto row = [&](const char* name, int taps, int fetches, double ms, double error) {
        std::printf("| %.0f | %s | %s | %d | %.1f | %.5f |\n", sigma, name,
                    taps > 0 ? std::to_string(taps).c_str() : "–", fetches, ms, error);
        csv << sigma << ',' << name << ',' << taps << ',' << fetches << ',' << ms << ',' << error
            << '\n';
      };
      row("full", 0, fullFetches, fullMs, 0.0);
      const auto [linearFetches, linearMs] = blurTimed(sigma, FilterMethod::kLinear, 0, image);
      row("linear", 0, linearFetches, linearMs, rmse(image, full, {"R", "G", "B"}));
      const int autoTaps = gaussianKernel(sigma, FilterMethod::kImportance).fetches;
      std::vector<int> counts = {4, 8, 16, 32, 64, 128, autoTaps};
      std::sort(counts.begin(), counts.end());
      counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
      for (int taps : counts) {
        if (taps >= fullFetches / 2 && taps != autoTaps) continue;
        const auto [f, ms] = blurTimed(sigma, FilterMethod::kImportance, taps, image);
        row(taps == autoTaps ? "importance (default M)" : "importance", taps, f, ms,
            rmse(image, full, {"R", "G", "B"}));
      }
      std::fflush(stdout);
    }
    csv.close();
    std::ofstream gp(out + "/post_filters.gp");
    gp << "set terminal pngcairo size 800,500 font ',10'\nset output '" << out
       << "/post_filters.png'\nset datafile separator ','\nset logscale xy 2\n"
          "set xlabel 'texel fetches per pixel (both passes)'\n"
          "set ylabel 'RMSE against the full kernel'\nset key top right\nplot ";
    bool first = true;
    for (int sigma : {2, 4, 8, 16, 32}) {
      gp << (first ? "" : ", ") << "'" << out << "/post_filters.csv' using ($1 == " << sigma
         << " && strcol(2) ne 'full' && strcol(2) ne 'linear' ? $4 : NaN):6 with linespoints "
            "title 'importance, σ = "
         << sigma << "'";
      first = false;
    }
    gp << "\n";
    gp.close();
    if (std::system(("gnuplot " + out + "/post_filters.gp").c_str()) == 0)
      std::printf("\nplot: %s/post_filters.png\n\n", out.c_str());
  }

  // (1b) Depth of field: importance-sampled disk taps against the full gather, focus at 8 m.
  {
    const compositor::Image frame = render(scene, {}).image;
    std::printf(
        "| largest circle (px) | method | taps M | fetches/px at the largest circle | "
        "DoF ms (upload + pass + read) | RMSE vs full |\n|---|---|---|---|---|---|\n");
    for (float radius : {4.0f, 8.0f, 16.0f}) {
      auto run = [&](FilterMethod method, int taps, compositor::Image& out) {
        DofSettings dof;
        dof.enabled = true;
        dof.focusDistance = 8.0f;
        dof.aperture = 0.5f;
        dof.maxRadius = radius;
        dof.method = method;
        dof.taps = taps;
        PostPass pass(BloomSettings{}, TonemapSettings{}, frame.width(), frame.height(), dof,
                      base.camera.fovYDegrees);
        (void)pass.depthOfField(frame);
        const double ms = medianOf3Ms([&] { out = pass.depthOfField(frame); });
        return std::pair{pass.dofFetches(), ms};
      };
      compositor::Image full, image;
      const auto [fullFetches, fullMs] = run(FilterMethod::kFull, 0, full);
      std::printf("| %.0f | full | – | %d | %.1f | 0 |\n", radius, fullFetches, fullMs);
      DofSettings defaults;
      defaults.maxRadius = radius;
      const int autoTaps = dofTapCount(defaults);
      std::vector<int> counts = {8, 16, 32, 64, 128, autoTaps};
      std::sort(counts.begin(), counts.end());
      counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
      for (int taps : counts) {
        if (2 * taps >= fullFetches && taps != autoTaps) continue;
        const auto [f, ms] = run(FilterMethod::kImportance, taps, image);
        std::printf("| %.0f | %s | %d | %d | %.1f | %.5f |\n", radius,
                    taps == autoTaps ? "importance (default M)" : "importance", taps, f, ms,
                    rmse(image, full, {"R", "G", "B"}));
      }
      std::fflush(stdout);
    }
    std::printf("\n");
  }

  // (2) Light shafts.
  const Run reference = render(scene, {"fog.steps=1024", "fog.interleave=1", "fog.gather=false"});
  std::printf("reference: 1024 steps, %.1f ms\n\n", reference.ms);
  std::printf(
      "| steps | pattern | gather | shadow fetches/px | scatter ms | RMSE vs 1024 steps |\n"
      "|---|---|---|---|---|---|\n");
  std::ofstream csv(out + "/post_shafts.csv");
  csv << "steps,pattern,gather,fetches,ms,rmse\n";
  // Curve by curve (each pattern and gather choice over the step counts), so the plot joins them.
  for (int n : {1, 2, 4})
    for (bool gather : {false, true})
      for (int steps : {4, 8, 16, 32, 64}) {
        if (n == 1 && gather) continue;
        const Run run = render(
            scene, {"fog.steps=" + std::to_string(steps), "fog.interleave=" + std::to_string(n),
                    std::string("fog.gather=") + (gather ? "true" : "false")});
        const double error =
            rmse(run.image, reference.image, {"scatter.R", "scatter.G", "scatter.B"});
        std::printf("| %d | %d×%d | %s | %d | %.1f | %.5f |\n", steps, n, n, gather ? "yes" : "no",
                    steps, run.ms, error);
        std::fflush(stdout);
        csv << steps << ',' << n << ',' << (gather ? 1 : 0) << ',' << steps << ',' << run.ms << ','
            << error << '\n';
      }
  csv.close();
  std::ofstream gp(out + "/post_shafts.gp");
  gp << "set terminal pngcairo size 800,500 font ',10'\nset output '" << out
     << "/post_shafts.png'\nset datafile separator ','\nset logscale xy 2\n"
        "set xlabel 'march steps (shadow-map fetches) per pixel'\n"
        "set ylabel 'RMSE of the scatter AOV against 1024 steps'\nset key top right\nplot ";
  const char* curves[][3] = {{"1", "0", "plain"},
                             {"2", "0", "2x2 offsets"},
                             {"2", "1", "2x2 offsets + gather"},
                             {"4", "0", "4x4 offsets"},
                             {"4", "1", "4x4 offsets + gather"}};
  for (int i = 0; i < 5; ++i)
    gp << (i ? ", " : "") << "'" << out << "/post_shafts.csv' using ($2 == " << curves[i][0]
       << " && $3 == " << curves[i][1] << " ? $1 : NaN):6 with linespoints title '" << curves[i][2]
       << "'";
  gp << "\n";
  gp.close();
  if (std::system(("gnuplot " + out + "/post_shafts.gp").c_str()) == 0)
    std::printf("\nplot: %s/post_shafts.png\n", out.c_str());
  return 0;
}
