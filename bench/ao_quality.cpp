// bench/ao_quality: every ambient method × N ∈ {4, 8, 16, 32} on the scenes of the fidelity suite
// against the Embree ground truth of `clusterlight reference ao` for the same G-buffer, R and μ:
// the embedded default, configs/room.toml, configs/terrain.toml (an imported mesh) and
// configs/ao/*.toml (floors seen at 5°, 18°, 45° and 80°, creases and corners, thin occluders, a
// dense organic mesh), each at several R. Per row: RMSE over surface pixels (from OpenImageIO's
// ImageBufAlgo::compare), the 99th percentile of |error| and the mean error against the
// obscurance O_ref, the RMSE against the visibility V_ref, SSIM, texel fetches per pixel and the AO
// pass's time (median of 3 after a warm-up; the pass ends with glFinish). Then the ambient
// transfers (obscurance, interreflection, multibounce) against the interreflection reference.
// Writes OUT/ao_quality.csv and, with gnuplot, OUT/ao_quality.png (error against fetches).
// Each setting with one depth layer, with two (ao.second_layer) and with two and the march
// (ao.steps).
//   build/bench/ao_quality [OUT folder] [scale] [scenes] [R factors] [p]
//   scale < 1 shrinks the images, for a quick run; scenes: comma-separated names (default all);
//   R factors: comma-separated multiples of each scene's ao.radius (default 1); p: the falloff
//   exponent for every scene (default each scene's; 16 makes μ nearly a step, the cosine-weighted
//   binary visibility within R that GTAO estimates).
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/measure.hpp"
#include "core/host_memory.hpp"
#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"
#include "node/app/config_file.hpp"
#include "node/gl/egl_context.hpp"
#include "node/reference/ao_reference.hpp"
#include "node/reference/embree_scene.hpp"
#include "node/reference/image_metrics.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/scene.hpp"

namespace {

using namespace cl;

// One channel as a single-channel OIIO image; background pixels set to 1 (as the references).
OIIO::ImageBuf channelBuf(const compositor::Image& image, const char* channel,
                          const std::vector<bool>& mask) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(image.width(), image.height(), 1, OIIO::TypeDesc::FLOAT));
  const int c = image.channelIndex(channel);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const float v = mask[static_cast<std::size_t>(y) * image.width() + x] ? image.at(x, y, c) : 1;
      buf.setpixel(x, y, &v, 1);
    }
  return buf;
}

// RMSE over the masked pixels from OIIO's compare over the whole frame (unmasked pixels agree).
double oiioRmse(const compositor::Image& a, const char* ca, const compositor::Image& b,
                const char* cb, const std::vector<bool>& mask) {
  const auto ia = channelBuf(a, ca, mask), ib = channelBuf(b, cb, mask);
  const auto result = OIIO::ImageBufAlgo::compare(ia, ib, 1.0f, 1.0f);
  const double all = static_cast<double>(mask.size());
  const double masked = static_cast<double>(std::count(mask.begin(), mask.end(), true));
  return result.rms_error * std::sqrt(all / std::max(masked, 1.0));
}

// The 99th percentile of |a − b| and the mean of a − b over the masked pixels.
std::pair<double, double> errorTail(const compositor::Image& a, const char* ca,
                                    const compositor::Image& b, const char* cb,
                                    const std::vector<bool>& mask) {
  const int ia = a.channelIndex(ca), ib = b.channelIndex(cb);
  std::vector<double> abs;
  double sum = 0.0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (!mask[static_cast<std::size_t>(y) * a.width() + x]) continue;
      const double d = static_cast<double>(a.at(x, y, ia)) - b.at(x, y, ib);
      abs.push_back(std::abs(d));
      sum += d;
    }
  if (abs.empty()) return {0.0, 0.0};
  const std::size_t k = std::min(abs.size() - 1, static_cast<std::size_t>(0.99 * abs.size()));
  std::nth_element(abs.begin(), abs.begin() + static_cast<std::ptrdiff_t>(k), abs.end());
  return {abs[k], sum / static_cast<double>(abs.size())};
}

std::vector<std::string> splitList(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) out.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

struct Row {
  std::string scene, setting, method;
  double radius = 0;
  int samples = 0, fetches = 0;
  double ms = 0, rmseAo = 0, p99Ao = 0, meanErrorAo = 0, rmseVolume = 0, ssimAo = 0, noise = 0;
};

// The settings every method runs in: "raw" shows the estimator alone (one sample pattern for
// every pixel, no blur), "pipeline" the defaults' interleaved rotations and blur; each with one
// depth layer, with the second (ao.second_layer) for the methods that read it, and with both
// layers and the march (ao.steps, the defaults) for the containment tests. The first two with
// one test a direction (steps = 1): the first round's estimator.
struct Setting {
  const char* name;
  bool pipeline, secondLayer, march;
};
constexpr Setting kSettings[] = {{"raw", false, false, false},
                                 {"pipeline", true, false, false},
                                 {"raw+layer2", false, true, false},
                                 {"pipeline+layer2", true, true, false},
                                 {"raw+layer2+march", false, true, true},
                                 {"pipeline+layer2+march", true, true, true}};

}  // namespace

int main(int argc, char** argv) {
  retainFreedMemory();
  mpi::Environment environment(argc, argv);
  const mpi::Communicator world = mpi::Communicator::world();
  const std::string out = argc > 1 ? argv[1] : "out/ao_quality";
  const double scale = argc > 2 ? std::atof(argv[2]) : 1.0;
  std::filesystem::create_directories(out);
  gl::EglContext context({0, false});
  std::printf("ao_quality: GL %s, %u threads for Embree\n\n", context.info().renderer.c_str(),
              std::thread::hardware_concurrency());

  const std::string source = CLUSTERLIGHT_SOURCE_DIR;
  const std::vector<std::pair<std::string, std::string>> allScenes = {
      {"default", ""},
      {"room", source + "/configs/room.toml"},
      {"terrain", source + "/configs/terrain.toml"},
      {"floor_05", source + "/configs/ao/floor_05.toml"},
      {"floor_18", source + "/configs/ao/floor_18.toml"},
      {"floor_45", source + "/configs/ao/floor_45.toml"},
      {"floor_80", source + "/configs/ao/floor_80.toml"},
      {"creases", source + "/configs/ao/creases.toml"},
      {"thin", source + "/configs/ao/thin.toml"},
      {"organic", source + "/configs/ao/organic.toml"}};
  std::vector<std::pair<std::string, std::string>> scenes;
  const std::vector<std::string> wanted =
      argc > 3 ? splitList(argv[3]) : std::vector<std::string>{};
  for (const auto& s : allScenes)
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), s.first) != wanted.end())
      scenes.push_back(s);
  if (scenes.empty()) {
    std::fprintf(stderr, "ao_quality: no scene named in '%s'\n", argv[3]);
    return 2;
  }
  std::vector<double> radiusFactors;
  for (const std::string& f : splitList(argc > 4 ? argv[4] : "1"))
    radiusFactors.push_back(std::atof(f.c_str()));
  const char* methods[] = {"uniform", "importance", "vao", "vao-slope", "gtao"};
  std::vector<Row> rows;
  std::printf(
      "| scene | R | setting | method | N | fetches/px | AO ms | RMSE vs O_ref | p99 of abs. error "
      "| "
      "mean error | RMSE vs V_ref | SSIM vs O_ref | noise (RMSE vs N=256) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> transferLines;
  for (const auto& [name, path] : scenes)
    for (const double factor : radiusFactors) {
      Config base = loadConfig(world, path, {}, {});
      base.image.width = std::max(16, static_cast<int>(base.image.width * scale));
      base.image.height = std::max(16, static_cast<int>(base.image.height * scale));
      base.ao.radius *= static_cast<float>(factor);
      if (argc > 5) base.ao.falloffExponent = static_cast<float>(std::atof(argv[5]));
      const Scene scene = buildScene(base);
      // Ground truth from the G-buffer every method sees.
      compositor::Image reference;
      double referenceSeconds = 0.0;
      {
        Renderer renderer(base, scene, scene.bounds);
        const compositor::Fragment gbuffer = renderer.renderGBufferFragment();
        const EmbreeScene rays(scene);
        AoReferenceSettings settings;
        settings.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const auto t0 = std::chrono::steady_clock::now();
        reference =
            referenceAo(base, rays, gbuffer, {0, 0, base.image.width, base.image.height}, settings);
        referenceSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      for (const Setting& setting : kSettings)
        for (const char* method : methods) {
          Config c = base;
          c.ao.method = kAoMethods.parse(method);
          c.ao.secondLayer = setting.secondLayer;
          // vao and gtao do not read the second layer, nor vao-slope the steps: their rows would
          // repeat.
          if (setting.secondLayer && !c.ao.readsSecondLayer()) continue;
          if (setting.march && !c.ao.marches()) continue;
          const AoSettings defaults;
          c.ao.steps = setting.march ? defaults.steps : 1;
          c.ao.interleave = setting.pipeline ? defaults.interleave : 1;
          c.ao.blurRadius = setting.pipeline ? defaults.blurRadius : 0;
          // The method's own limit (N = 256): RMSE against it is the noise at N, the rest bias.
          c.ao.samples = 256;
          compositor::Image converged;
          {
            Renderer renderer(c, scene, scene.bounds);
            converged = renderer.render({0, 0, c.image.width, c.image.height}).image;
          }
          for (int n : {4, 8, 16, 32}) {
            c.ao.samples = n;
            Renderer renderer(c, scene, scene.bounds);
            const Region all{0, 0, c.image.width, c.image.height};
            (void)renderer.render(all);  // warm-up: shader compilation
            std::vector<double> ms;
            RegionResult frame;
            for (int r = 0; r < 3; ++r) {
              frame = renderer.render(all);
              for (const auto& p : frame.passes)
                if (p.name == "ao") ms.push_back(p.milliseconds);
            }
            const std::vector<bool> mask = surfaceMask(frame.image);
            const auto [p99, meanError] = errorTail(frame.image, "ao", reference, "ao", mask);
            Row row{name,
                    setting.name,
                    method,
                    base.ao.radius,
                    n,
                    aoFetchesPerPixel(c.ao),
                    bench::median(ms),
                    oiioRmse(frame.image, "ao", reference, "ao", mask),
                    p99,
                    meanError,
                    oiioRmse(frame.image, "ao", reference, "volume", mask),
                    ssim({frame.image, "ao"}, {reference, "ao"}, mask),
                    oiioRmse(frame.image, "ao", converged, "ao", mask)};
            std::printf(
                "| %s | %g | %s | %s | %d | %d | %.1f | %.4f | %.4f | %+.4f | %.4f | %.4f | %.4f "
                "|\n",
                name.c_str(), row.radius, setting.name, method, n, row.fetches, row.ms, row.rmseAo,
                row.p99Ao, row.meanErrorAo, row.rmseVolume, row.ssimAo, row.noise);
            std::fflush(stdout);
            rows.push_back(row);
          }
        }
      // Transfers on the same obscurance (importance and vao-slope at N = 16): W against the walk.
      for (const char* method : {"importance", "vao-slope"})
        for (const char* transfer : {"obscurance", "interreflection", "multibounce"}) {
          Config c = base;
          c.ao.method = kAoMethods.parse(method);
          c.ao.samples = 16;
          c.ao.transfer = kAoTransfers.parse(transfer);
          Renderer renderer(c, scene, scene.bounds);
          const compositor::Image image =
              renderer.render({0, 0, c.image.width, c.image.height}).image;
          const std::vector<bool> mask = surfaceMask(image);
          double sum = 0.0;
          for (const char* ch : {"R", "G", "B"})
            sum += std::pow(oiioRmse(image, (std::string("transfer.") + ch).c_str(), reference,
                                     (std::string("transfer.") + ch).c_str(), mask),
                            2);
          char line[256];
          std::snprintf(line, sizeof line, "| %s | %g | %s | %s | %.4f |", name.c_str(),
                        base.ao.radius, method, transfer, std::sqrt(sum / 3.0));
          transferLines.push_back(line);
        }
      double rays = 0.0;
      const int raysChannel = reference.channelIndex("rays");
      for (int y = 0; y < reference.height(); ++y)
        for (int x = 0; x < reference.width(); ++x) rays += reference.at(x, y, raysChannel);
      std::printf("| %s | %g | reference: %d×%d, %.0f rays/px, %.1f s |||||||||||\n", name.c_str(),
                  base.ao.radius, base.image.width, base.image.height,
                  rays / (static_cast<double>(reference.width()) * reference.height()),
                  referenceSeconds);
    }
  std::printf(
      "\n| scene | R | method (N = 16) | transfer | RMSE of T vs walk reference |\n"
      "|---|---|---|---|---|\n");
  for (const auto& l : transferLines) std::printf("%s\n", l.c_str());

  // CSV and the plot.
  {
    std::ofstream csv(out + "/ao_quality.csv");
    csv << "scene,radius,setting,method,samples,fetches,ms,rmse_ao,p99_ao,mean_error_ao,"
           "rmse_volume,ssim_ao,noise\n";
    for (const Row& r : rows)
      csv << r.scene << ',' << r.radius << ',' << r.setting << ',' << r.method << ',' << r.samples
          << ',' << r.fetches << ',' << r.ms << ',' << r.rmseAo << ',' << r.p99Ao << ','
          << r.meanErrorAo << ',' << r.rmseVolume << ',' << r.ssimAo << ',' << r.noise << '\n';
  }
  {
    std::ofstream gp(out + "/ao_quality.gp");
    // A row per scene (its first R): the first round's estimator raw (one layer, one test a
    // direction) and the defaults (two layers, the march, interleave and blur).
    gp << "set terminal pngcairo size 1200," << 300 * scenes.size() << " font ',9'\nset output '"
       << out
       << "/ao_quality.png'\nset termoption noenhanced\nset datafile separator ','\n"
          "set logscale x 2\nset key top right\n"
          "set xlabel 'texel fetches per pixel'\nset ylabel 'RMSE against the Embree obscurance'\n"
          "set multiplot layout "
       << scenes.size() << ",2\n";
    for (const auto& [name, path] : scenes)
      for (const char* setting : {"raw", "pipeline+layer2+march"}) {
        double radius = 0.0;
        for (const Row& r : rows)
          if (r.scene == name) {
            radius = r.radius;
            break;
          }
        gp << "set title '" << name << ", R = " << radius << ", " << setting << "'\nplot ";
        bool first = true;
        for (const char* m : methods) {
          gp << (first ? "" : ", ") << "'" << out << "/ao_quality.csv' using "
             << "(strcol(1) eq '" << name << "' && abs($2 - " << radius
             << ") < 1e-6 && strcol(3) eq '" << setting << "' && strcol(4) eq '" << m
             << "' ? $6 : NaN):8 with linespoints title '" << m << "'";
          first = false;
        }
        gp << "\n";
      }
    gp << "unset multiplot\n";
  }
  const std::string plot = "gnuplot " + out + "/ao_quality.gp";
  if (std::system(plot.c_str()) == 0)
    std::printf("\nplot: %s/ao_quality.png\n", out.c_str());
  else
    std::printf("\n(gnuplot failed or is missing: no plot; the CSV is %s/ao_quality.csv)\n",
                out.c_str());
  return 0;
}
