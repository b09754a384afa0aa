// bench/ao_quality: every ambient method × N ∈ {4, 8, 16, 32} on three scenes (the embedded
// default, configs/room.toml, configs/terrain.toml with its imported mesh) against the Embree
// ground truth of `clusterlight reference ao` for the same G-buffer, R and μ: RMSE over surface
// pixels (from OpenImageIO's ImageBufAlgo::compare), SSIM, texel fetches per pixel and the AO
// pass's time (median of 3 after a warm-up; the pass ends with glFinish). Then the ambient
// transfers (obscurance, interreflection, multibounce) against the interreflection reference.
// Writes OUT/ao_quality.csv and, with gnuplot, OUT/ao_quality.png (error against fetches).
// Each setting once with one depth layer and once with two (ao.second_layer).
//   build/bench/ao_quality [OUT folder] [scale]   (scale < 1 shrinks the images, for a quick run)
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

struct Row {
  std::string scene, setting, method;
  int samples = 0, fetches = 0;
  double ms = 0, rmseAo = 0, rmseVolume = 0, ssimAo = 0, noise = 0;
};

// The settings every method runs in: "raw" shows the estimator alone (one sample pattern for
// every pixel, no blur), "pipeline" the defaults (4×4 interleaved rotations, 5×5 blur); each
// also with the second depth layer (ao.second_layer) for the methods that read it.
struct Setting {
  const char* name;
  int interleave, blur;
  bool secondLayer;
};
constexpr Setting kSettings[] = {{"raw", 1, 0, false},
                                 {"pipeline", 4, 2, false},
                                 {"raw+layer2", 1, 0, true},
                                 {"pipeline+layer2", 4, 2, true}};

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
  const std::pair<std::string, std::string> scenes[] = {
      {"default", ""},
      {"room", source + "/configs/room.toml"},
      {"terrain", source + "/configs/terrain.toml"}};
  const char* methods[] = {"uniform", "importance", "vao", "vao-slope", "gtao"};
  std::vector<Row> rows;
  std::printf(
      "| scene | setting | method | N | fetches/px | AO ms | RMSE vs O_ref | RMSE vs V_ref | "
      "SSIM vs O_ref | noise (RMSE vs N=256) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> transferLines;
  for (const auto& [name, path] : scenes) {
    Config base = loadConfig(world, path, {}, {});
    base.image.width = std::max(16, static_cast<int>(base.image.width * scale));
    base.image.height = std::max(16, static_cast<int>(base.image.height * scale));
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
        // vao and gtao do not read the second layer: their rows would repeat.
        if (setting.secondLayer &&
            (c.ao.method == AoMethod::kVao || c.ao.method == AoMethod::kGtao))
          continue;
        c.ao.interleave = setting.interleave;
        c.ao.blurRadius = setting.blur;
        c.ao.secondLayer = setting.secondLayer;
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
          Row row{name,
                  setting.name,
                  method,
                  n,
                  aoFetchesPerPixel(c.ao),
                  bench::median(ms),
                  oiioRmse(frame.image, "ao", reference, "ao", mask),
                  oiioRmse(frame.image, "ao", reference, "volume", mask),
                  ssim({frame.image, "ao"}, {reference, "ao"}, mask),
                  oiioRmse(frame.image, "ao", converged, "ao", mask)};
          std::printf("| %s | %s | %s | %d | %d | %.1f | %.4f | %.4f | %.4f | %.4f |\n",
                      name.c_str(), setting.name, method, n, row.fetches, row.ms, row.rmseAo,
                      row.rmseVolume, row.ssimAo, row.noise);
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
        std::snprintf(line, sizeof line, "| %s | %s | %s | %.4f |", name.c_str(), method, transfer,
                      std::sqrt(sum / 3.0));
        transferLines.push_back(line);
      }
    double rays = 0.0;
    const int raysChannel = reference.channelIndex("rays");
    for (int y = 0; y < reference.height(); ++y)
      for (int x = 0; x < reference.width(); ++x) rays += reference.at(x, y, raysChannel);
    std::printf("| %s | reference: %d×%d, %.0f rays/px, %.1f s |||||||||\n", name.c_str(),
                base.image.width, base.image.height,
                rays / (static_cast<double>(reference.width()) * reference.height()),
                referenceSeconds);
  }
  std::printf(
      "\n| scene | method (N = 16) | transfer | RMSE of T vs walk reference |\n"
      "|---|---|---|---|\n");
  for (const auto& l : transferLines) std::printf("%s\n", l.c_str());

  // CSV and the plot.
  {
    std::ofstream csv(out + "/ao_quality.csv");
    csv << "scene,setting,method,samples,fetches,ms,rmse_ao,rmse_volume,ssim_ao,noise\n";
    for (const Row& r : rows)
      csv << r.scene << ',' << r.setting << ',' << r.method << ',' << r.samples << ',' << r.fetches
          << ',' << r.ms << ',' << r.rmseAo << ',' << r.rmseVolume << ',' << r.ssimAo << ','
          << r.noise << '\n';
  }
  {
    std::ofstream gp(out + "/ao_quality.gp");
    gp << "set terminal pngcairo size 1500,1800 font ',10'\nset output '" << out
       << "/ao_quality.png'\nset datafile separator ','\nset logscale x 2\nset key top right\n"
          "set xlabel 'texel fetches per pixel'\nset ylabel 'RMSE against the Embree obscurance'\n"
          "set multiplot layout 4,3\n";
    for (const Setting& setting : kSettings)
      for (const auto& [name, path] : scenes) {
        gp << "set title '" << name << ", " << setting.name << "'\nplot ";
        bool first = true;
        for (const char* m : methods) {
          gp << (first ? "" : ", ") << "'" << out << "/ao_quality.csv' using "
             << "(strcol(1) eq '" << name << "' && strcol(2) eq '" << setting.name
             << "' && strcol(3) eq '" << m << "' ? $5 : NaN):7 with linespoints title '" << m
             << "'";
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
