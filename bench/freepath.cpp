// bench/freepath: the free-path estimators judged by efficiency — 1 / (mean squared error × time)
// and 1 / (mean squared error × work), work = density look-ups + DDA steps — on the GPU's own
// sampler code (shaders/common/freepath.glsl, through the probe and through the path tracer):
//  (a) transmittance along chords through the medium (the camera's T and next-event estimation
//      use it on every path): ratio tracking against the global majorant (Woodcock) and against
//      the majorant grid, residual ratio tracking on control grids of every cell size and rate,
//      unbiased raymarching, the track-length estimator on both samplers,
//      and the jittered one-voxel raymarch (biased), each estimate against exp(−τ) of the stored
//      field integrated on the CPU;
//  (b) distance sampling: delta tracking against the global majorant and the majorant grid at
//      every cell size (the same distribution: the estimand is the escape indicator, its variance
//      T(1 − T) for every sampler, so only the cost differs), decomposition tracking's free real
//      collisions counted as look-ups saved;
//  (c) the multiple-scattering image of each medium, lit by the sun, by the renderer (tile mode,
//      one rank): per-pixel variance across independent seeds, the volume pass's time and work.
// Four media: a smooth fBm cloud (squared), dense hard blobs in a thin haze, smooth Gaussian blobs
// (max/mean ≥ 100) and a thin shell with sharp edges read from an OpenVDB file.
//   build/bench/freepath [OUT folder] [--parts abc] [--medium NAME] [--image WxH] [--paths N]
//                        [--repeat N] [--cases DIGITS] [--set KEY=VALUE]...
//     writes OUT/freepath_{transmittance,distance,image}.csv for the parts run (all three by
//     default) and prints Markdown tables; --medium: one medium only (cloud, blobs, gaussians,
//     "shell (VDB)"); the image 64×48 at 16 paths a pixel unless told, each case's time the
//     median of --repeat renders (3), --cases the image's cases by index (all ten; the first
//     is the base of the ratios), --set changing its config
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "mpi/environment.hpp"
#include "node/config/config.hpp"
#include "node/gl/egl_context.hpp"
#include "node/passes/freepath_probe.hpp"
#include "node/render/renderer.hpp"
#include "node/scene/control_grid.hpp"
#include "node/scene/majorant_grid.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume_data.hpp"

namespace {

using namespace cl;

struct Medium {
  std::string name, file;  // file: the medium as an OpenVDB file (for the renderer)
  VolumeSettings settings;
  VolumeData data;
};

// A fixed stream of uniform numbers in [0, 1) (64-bit LCG, the top 24 bits): the same media and
// chords on every run.
struct Lcg {
  std::uint64_t state;
  float operator()() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(state >> 40) / 16777216.0f;
  }
};

// 130³ voxels over [−2, 2]³ (128 voxels across, one ghost voxel each side) filled by `density`.
template <class F>
Medium denseMedium(const std::string& name, F density) {
  Medium m;
  m.name = name;
  m.settings.source = VolumeSource::kBox;
  m.settings.extinction = 1.0f;
  DenseVolume& v = m.data.block;
  v.size = glm::ivec3(130);
  v.voxelSize = 4.0f / 128.0f;
  v.origin = glm::vec3(-2.0f);
  v.first = glm::ivec3(-1);
  v.values.assign(static_cast<std::size_t>(130) * 130 * 130, 0.0f);
  for (int k = 0; k < 130; ++k)
    for (int j = 0; j < 130; ++j)
      for (int i = 0; i < 130; ++i)
        v.values[(static_cast<std::size_t>(k) * 130 + j) * 130 + i] = density(glm::vec3(i, j, k));
  // The box of the voxel centres (beyond them the texture clamps, the CPU's field falls to 0).
  m.data.whole.extend(v.origin + glm::vec3(v.first) * v.voxelSize);
  m.data.whole.extend(v.origin + glm::vec3(v.first + v.size - 1) * v.voxelSize);
  m.data.traced = m.data.whole;
  return m;
}

Medium cloud() {
  Medium m;
  m.name = "cloud";
  VolumeSettings& s = m.settings;
  s.source = VolumeSource::kCloud;
  s.lo = glm::vec3(-2.0f);
  s.hi = glm::vec3(2.0f);
  s.voxelSize = 4.0f / 128.0f;
  s.density = 8.0f;
  s.extinction = 1.0f;
  m.data = volumeData(s, volumeExtent(s), nullptr);
  // Squared (peak kept): denser cores, thinner wisps — max/mean over the box above 20.
  std::vector<float>& v = m.data.block.values;
  const float peak = *std::max_element(v.begin(), v.end());
  for (float& x : v) x = x * x / peak;
  return m;
}

// 24 dense blobs (radius 3 voxels, density 40, hard-edged) in a haze of density 0.05.
Medium blobs() {
  Lcg uniform{12345};
  std::vector<glm::vec3> centres;
  for (int b = 0; b < 24; ++b)
    centres.emplace_back(8 + uniform() * 112, 8 + uniform() * 112, 8 + uniform() * 112);
  return denseMedium("blobs", [&](glm::vec3 p) {
    for (const glm::vec3& c : centres) {
      const glm::vec3 d = p - c;
      if (d.x * d.x + d.y * d.y + d.z * d.z <= 9.0f) return 40.0f;
    }
    return 0.05f;
  });
}

// 24 smooth Gaussian blobs (σ 1.5–4.5 voxels, peaks 10–60) over nothing: max/mean above 100.
Medium gaussians() {
  Lcg uniform{4242};
  struct Blob {
    glm::vec3 c;
    float sigma, peak;
  };
  std::vector<Blob> set;
  for (int b = 0; b < 24; ++b)
    set.push_back({glm::vec3(16 + uniform() * 96, 16 + uniform() * 96, 16 + uniform() * 96),
                   1.5f + 3.0f * uniform(), 10.0f + 50.0f * uniform()});
  return denseMedium("gaussians", [&](glm::vec3 p) {
    float v = 0.0f;
    for (const Blob& b : set) {
      const glm::vec3 d = p - b.c;
      const float r2 = d.x * d.x + d.y * d.y + d.z * d.z;
      if (r2 < 16.0f * b.sigma * b.sigma) v += b.peak * std::exp(-0.5f * r2 / (b.sigma * b.sigma));
    }
    return v;
  });
}

// The thin shell (0.85 < r < 0.95 of the half-box, density 12, 0 elsewhere: edges one voxel wide),
// written as an OpenVDB file and read back as the renderer reads a file.
Medium shell(const std::filesystem::path& folder) {
  Medium m;
  m.name = "shell (VDB)";
  m.file = (folder / "freepath_shell.vdb").string();
  const Bounds box{glm::vec3(-2.0f), glm::vec3(2.0f)};
  writeProceduralVdb(ProceduralVolume::kThinShell, box, 4.0f / 128.0f, 12.0f, m.file, "density");
  VolumeSettings& s = m.settings;
  s.source = VolumeSource::kFile;
  s.file = m.file;
  s.extinction = 1.0f;
  m.data = volumeData(s, volumeExtent(s), nullptr);
  return m;
}

// Chords through the traced box: from a random point on a sphere around it towards a random
// point inside, clipped to the box.
std::vector<ProbeRay> chords(const Bounds& box, int count) {
  Lcg uniform{777};
  std::vector<ProbeRay> out;
  const glm::vec3 c = box.center(), half = 0.5f * (box.hi - box.lo);
  while (static_cast<int>(out.size()) < count) {
    const float z = 2 * uniform() - 1, phi = 6.2831853f * uniform();
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const glm::vec3 o =
        c + 3.0f * glm::length(half) * glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
    const glm::vec3 target =
        box.lo + glm::vec3(uniform(), uniform(), uniform()) * (box.hi - box.lo);
    const glm::vec3 d = glm::normalize(target - o);
    float t0 = 0.0f, t1 = 1e30f;
    for (int k = 0; k < 3; ++k) {
      float a = (box.lo[k] - o[k]) / d[k], b = (box.hi[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a), t1 = std::min(t1, b);
    }
    if (t1 > t0) out.push_back({o, d, t0, t1});
  }
  return out;
}

// exp(−τ) of the stored trilinear field along each chord (midpoint rule, steps of at most 1/16
// voxel).
std::vector<double> exactTransmittance(const Medium& m, const std::vector<ProbeRay>& rays) {
  std::vector<double> out;
  const DenseVolume& v = m.data.block;
  for (const ProbeRay& r : rays) {
    const int n = std::max(1, static_cast<int>(std::ceil((r.t1 - r.t0) / (v.voxelSize / 16.0f))));
    const double h = (r.t1 - r.t0) / n;
    double tau = 0.0;
    for (int i = 0; i < n; ++i)
      tau += v.trilinear(r.origin + static_cast<float>(r.t0 + (i + 0.5) * h) * r.direction);
    out.push_back(std::exp(-tau * h * m.settings.extinction));
  }
  return out;
}

struct Row {
  std::string estimator, cell;
  double bias = 0.0, biasError = 0.0, mse = 0.0;
  double lookups = 0.0, dda = 0.0, tentative = 0.0, nsPerPath = 0.0;
  [[nodiscard]] double perTime() const { return 1.0 / (mse * nsPerPath * 1e-9); }
  [[nodiscard]] double perWork() const { return 1.0 / (mse * std::max(lookups + dda, 1e-9)); }
};

constexpr int kChords = 1024;
constexpr int kSamples = 1 << 18;

// One estimator's row: the best of two dispatches' time, the errors of both.
Row measure(const Medium& m, const std::vector<ProbeRay>& rays, const std::vector<double>& exact,
            ProbeTrace trace) {
  FreePathProbe probe(m.settings, m.data);
  (void)probe.run(rays, 1 << 15, 99, trace);  // warm-up (shader compilation, first touch)
  Row row;
  double sum = 0.0, sum2 = 0.0, ms = 1e300;
  VolumeCounters work;
  for (int rep = 0; rep < 2; ++rep) {
    const ProbeResult r = probe.run(rays, kSamples, 1 + rep, trace);
    ms = std::min(ms, r.milliseconds);
    work += r.counters;
    for (int i = 0; i < kSamples; ++i) {
      const double ref = exact[static_cast<std::size_t>(i) % rays.size()];
      const double estimate =
          trace == ProbeTrace::kDistance ? (r.distance[i] < 0.0f ? 1.0 : 0.0) : r.transmittance[i];
      const double e = estimate - ref;
      sum += e, sum2 += e * e;
    }
  }
  const double n = 2.0 * kSamples, paths = n;
  row.bias = sum / n;
  row.mse = sum2 / n;
  row.biasError = std::sqrt(std::max(row.mse - row.bias * row.bias, 0.0) / n);
  row.lookups = static_cast<double>(work.lookups) / paths;
  row.tentative = static_cast<double>(work.tentative) / paths;
  row.dda = static_cast<double>(work.ddaSteps) / paths;
  row.nsPerPath = ms * 1e6 / kSamples;
  return row;
}

// The row of `base` with its settings changed by `configure`, labelled.
template <class Configure>
Row measureRow(const Medium& base, const std::vector<ProbeRay>& rays,
               const std::vector<double>& exact, ProbeTrace trace, const std::string& name,
               const std::string& cell, Configure configure) {
  Medium m = base;
  configure(m.settings);
  Row r = measure(m, rays, exact, trace);
  r.estimator = name, r.cell = cell;
  return r;
}

void printRow(const std::string& medium, const Row& r, const Row& base, std::ofstream& csv,
              const char* part) {
  std::printf(
      "| %s | %s | %s | %+.5f ± %.5f | %.5f | %.1f | %.1f | %.1f | %.0f | %.2f× | %.2f× |\n",
      medium.c_str(), r.estimator.c_str(), r.cell.c_str(), r.bias, r.biasError, std::sqrt(r.mse),
      r.lookups, r.tentative, r.dda, r.nsPerPath, r.perTime() / base.perTime(),
      r.perWork() / base.perWork());
  csv << part << ",\"" << medium << "\",\"" << r.estimator << "\",\"" << r.cell << "\"," << r.bias
      << "," << r.biasError << "," << r.mse << "," << r.lookups << "," << r.tentative << ","
      << r.dda << "," << r.nsPerPath << "," << r.perTime() << "," << r.perWork() << "\n";
}

const char* kHeader =
    "| medium | estimator | cell | bias ± SE | RMSE | look-ups/path | tentative/path | DDA/path | "
    "ns/path | efficiency ÷ woodcock (time) | (work) |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|\n";

void transmittance(const Medium& base, std::ofstream& csv) {
  const std::vector<ProbeRay> rays = chords(base.data.traced, kChords);
  const std::vector<double> exact = exactTransmittance(base, rays);
  const DenseVolume& v = base.data.block;
  const double opv = base.settings.extinction * v.voxelSize;
  const ControlGrid model = chooseControl(v, opv);
  auto run = [&](const std::string& name, const std::string& cell, auto configure) {
    return measureRow(base, rays, exact, ProbeTrace::kTransmittance, name, cell, configure);
  };
  const Row woodcock = run("woodcock, ratio", "—", [](VolumeSettings& s) {
    s.sampler = FreePathSampler::kWoodcock;
    s.transmittance = TransmittanceEstimator::kRatio;
  });
  printRow(base.name, woodcock, woodcock, csv, "transmittance");
  const MajorantChoice grid = chooseMajorant(v, opv);
  printRow(base.name,
           run("majorant-grid, ratio", std::to_string(grid.cellVoxels) + (grid.runs ? " runs" : ""),
               [](VolumeSettings& s) {
                 s.sampler = FreePathSampler::kMajorantGrid;
                 s.transmittance = TransmittanceEstimator::kRatio;
               }),
           woodcock, csv, "transmittance");
  for (int cell : {1, 2, 4, 8, 16}) {
    const ControlGrid c = chooseControl(v, opv, cell);
    const std::string label = std::to_string(cell) + (c.runs ? " runs" : "") + ", k " +
                              std::to_string(static_cast<int>(c.rate)) +
                              (cell == model.cellVoxels ? " (model)" : "");
    printRow(base.name,
             run("residual", label,
                 [&](VolumeSettings& s) {
                   s.transmittance = TransmittanceEstimator::kResidual;
                   s.controlCellVoxels = cell;
                 }),
             woodcock, csv, "transmittance");
  }
  for (float k : {1.0f, 4.0f, 16.0f}) {
    if (k == model.rate) continue;  // the model's row is above
    const std::string label = std::to_string(model.cellVoxels) + (model.runs ? " runs" : "") +
                              ", k " + std::to_string(static_cast<int>(k));
    printRow(base.name,
             run("residual", label,
                 [&](VolumeSettings& s) {
                   s.transmittance = TransmittanceEstimator::kResidual;
                   s.controlCellVoxels = model.cellVoxels;
                   s.runs = model.runs ? MajorantRunMode::kOn : MajorantRunMode::kOff;
                   s.residualRate = k;
                 }),
             woodcock, csv, "transmittance");
  }
  const ControlGrid marchModel = chooseRaymarchControl(v, 1.0);
  for (int cell : {1, 2, 4, 8, 16})
    for (float step : {1.0f, 2.0f}) {
      if (step == 2.0f && cell != marchModel.cellVoxels) continue;
      const std::string label = std::to_string(cell) + ", step " +
                                std::to_string(static_cast<int>(step)) +
                                (cell == marchModel.cellVoxels && step == 1.0f ? " (model)" : "");
      printRow(base.name,
               run("unbiased raymarch", label,
                   [&](VolumeSettings& s) {
                     s.transmittance = TransmittanceEstimator::kUnbiasedRaymarch;
                     s.controlCellVoxels = cell;
                     s.step = step * v.voxelSize;
                   }),
               woodcock, csv, "transmittance");
    }
  for (FreePathSampler sampler : {FreePathSampler::kWoodcock, FreePathSampler::kMajorantGrid})
    printRow(base.name,
             run(kFreePathSamplers.name(sampler) + ", track-length",
                 sampler == FreePathSampler::kWoodcock
                     ? "—"
                     : std::to_string(grid.cellVoxels) + (grid.runs ? " runs" : ""),
                 [&](VolumeSettings& s) {
                   s.sampler = sampler;
                   s.transmittance = TransmittanceEstimator::kTrackLength;
                 }),
             woodcock, csv, "transmittance");
  printRow(base.name,
           run("raymarch (1 voxel, jittered)", "—",
               [](VolumeSettings& s) { s.sampler = FreePathSampler::kRaymarch; }),
           woodcock, csv, "transmittance");
}

void distances(const Medium& base, std::ofstream& csv) {
  const std::vector<ProbeRay> rays = chords(base.data.traced, kChords);
  const std::vector<double> exact = exactTransmittance(base, rays);
  const DenseVolume& v = base.data.block;
  const MajorantChoice model = chooseMajorant(v, base.settings.extinction * v.voxelSize);
  auto run = [&](const std::string& name, const std::string& cell, auto configure) {
    return measureRow(base, rays, exact, ProbeTrace::kDistance, name, cell, configure);
  };
  const Row woodcock =
      run("woodcock", "—", [](VolumeSettings& s) { s.sampler = FreePathSampler::kWoodcock; });
  printRow(base.name, woodcock, woodcock, csv, "distance");
  for (int cell : {1, 2, 4, 8, 16, 32})
    for (bool runs : {false, true}) {
      const bool chosen = cell == model.cellVoxels && runs == model.runs;
      printRow(base.name,
               run("majorant-grid",
                   std::to_string(cell) + (runs ? " runs" : "") + (chosen ? " (model)" : ""),
                   [&](VolumeSettings& s) {
                     s.sampler = FreePathSampler::kMajorantGrid;
                     s.cellVoxels = cell;
                     s.runs = runs ? MajorantRunMode::kOn : MajorantRunMode::kOff;
                   }),
               woodcock, csv, "distance");
    }
}

// The medium's multiple-scattering image (sun from above and behind, the sky behind, 16
// bounces), 64×48, at 16 paths per pixel, four seeds: per pixel the variance across the seeds of
// one image's composed luminance (L + T·sky: the camera's transmittance shows in it) and of its
// transmittance alone, their means over the pixels; the volume pass's time and look-ups + DDA
// steps per pixel.
struct ImageRow {
  std::string sampler;
  double variance = 0.0, varianceT = 0.0, ms = 0.0, work = 0.0;
};

struct ImageOptions {
  int width = 64, height = 48, paths = 16;
  std::vector<std::string> overrides;  // --set: more key=value for the image's config
};

ImageRow image(const Medium& base, const std::string& sampler, const std::string& camera,
               const std::string& shadow, int every, bool forced, const ImageOptions& size) {
  const std::string text = R"(
    [camera]
    position = [0.0, 0.5, 7.5]
    look_at = [0.0, 0.0, 0.0]
    fov_y = 38.0
    [sun]
    direction = [0.3, 1.0, -0.4]
    [fog]
    enabled = false
    [bloom]
    enabled = false
    [ao]
    method = "off"
    [volume]
    type = "file"
    file = ")" + base.file +
                           R"("
    albedo = 0.95
    bounces = 16
  )";
  constexpr int kSeeds = 4;
  std::vector<std::vector<double>> lum(kSeeds), trans(kSeeds);
  ImageRow row;
  row.sampler = sampler + ", " + camera + " / " + shadow;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::vector<std::string> overrides = {
        "volume.sampler=\"" + sampler + "\"",
        "volume.transmittance=\"" + camera + "\"",
        "volume.shadow_transmittance=\"" + shadow + "\"",
        "volume.seed=" + std::to_string(seed + 1),
        "image.width=" + std::to_string(size.width),
        "image.height=" + std::to_string(size.height),
        "volume.samples=" + std::to_string(size.paths),
        "volume.transmittance_every=" + std::to_string(every),
        std::string("volume.forced_collision=") + (forced ? "true" : "false")};
    overrides.insert(overrides.end(), size.overrides.begin(), size.overrides.end());
    const Config config = parseConfig(text, "freepath.toml", overrides);
    Scene scene = buildScene(config);
    const std::optional<VolumeData> volume = wholeVolume(config.volume, scene);
    Renderer renderer(config, scene, scene.bounds, volume ? &*volume : nullptr);
    (void)renderer.render({0, 0, 8, 8});  // warm-up: programs compiled, textures touched
    const RegionResult r = renderer.render({0, 0, config.image.width, config.image.height});
    for (const PassTime& p : r.passes)
      if (p.name == "volume") row.ms += p.milliseconds / kSeeds;
    const double pixels = static_cast<double>(config.image.width) * config.image.height;
    row.work += static_cast<double>(r.volume.lookups + r.volume.ddaSteps) / pixels / kSeeds;
    const int cr = r.image.channelIndex("R"), cg = r.image.channelIndex("G"),
              cb = r.image.channelIndex("B"), ct = r.image.channelIndex("volume.T");
    for (int y = 0; y < r.image.height(); ++y)
      for (int x = 0; x < r.image.width(); ++x) {
        lum[seed].push_back(0.2126 * r.image.at(x, y, cr) + 0.7152 * r.image.at(x, y, cg) +
                            0.0722 * r.image.at(x, y, cb));
        trans[seed].push_back(r.image.at(x, y, ct));
      }
  }
  auto meanVariance = [&](const std::vector<std::vector<double>>& v) {
    double total = 0.0;
    const std::size_t n = v[0].size();
    for (std::size_t i = 0; i < n; ++i) {
      double mean = 0.0, ss = 0.0;
      for (int s = 0; s < kSeeds; ++s) mean += v[s][i] / kSeeds;
      for (int s = 0; s < kSeeds; ++s) ss += (v[s][i] - mean) * (v[s][i] - mean);
      total += ss / (kSeeds - 1) / static_cast<double>(n);
    }
    return total;
  };
  row.variance = meanVariance(lum);
  row.varianceT = meanVariance(trans);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  mpi::Environment environment(argc, argv);
  std::filesystem::path out = "bench/results";
  std::string parts = "abc", only, cases = "0123456789";
  int repeat = 3;
  ImageOptions size;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--parts" && i + 1 < argc) {
      parts = argv[++i];
    } else if (a == "--image" && i + 1 < argc &&
               std::sscanf(argv[i + 1], "%dx%d", &size.width, &size.height) == 2) {
      ++i;
    } else if (a == "--paths" && i + 1 < argc) {
      size.paths = std::atoi(argv[++i]);
    } else if (a == "--set" && i + 1 < argc) {
      size.overrides.emplace_back(argv[++i]);
    } else if (a == "--cases" && i + 1 < argc) {
      cases = argv[++i];
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "--medium" && i + 1 < argc) {
      only = argv[++i];
    } else if (!a.empty() && a[0] != '-') {
      out = a;
    } else {
      std::fprintf(stderr,
                   "usage: freepath [OUT] [--parts abc] [--medium NAME] [--image WxH] "
                   "[--paths N] [--repeat N] [--cases 0123456789] [--set KEY=VALUE]...\n"
                   "freepath: unknown or incomplete option '%s'\n",
                   a.c_str());
      return 2;
    }
  }
  if (size.width < 1 || size.height < 1 || size.paths < 1 || repeat < 1 || cases.empty() ||
      cases.find_first_not_of("0123456789") != std::string::npos ||
      parts.find_first_not_of("abc") != std::string::npos) {
    std::fprintf(stderr,
                 "freepath: --image needs W×H ≥ 1, --paths and --repeat ≥ 1, --parts of a, b, c, "
                 "--cases of 0–9\n");
    return 2;
  }
  std::filesystem::create_directories(out);
  gl::EglContext context({0, false});
  std::printf("GL: %s\n", context.info().renderer.c_str());
  // The media's files in a folder of this run, removed at the end.
  const std::filesystem::path files = std::filesystem::temp_directory_path() /
                                      ("clusterlight-freepath-" + std::to_string(::getpid()));
  std::filesystem::create_directories(files);
  std::vector<Medium> media = {cloud(), blobs(), gaussians(), shell(files)};
  std::erase_if(media, [&](const Medium& m) { return !only.empty() && m.name != only; });
  if (media.empty()) {
    std::fprintf(stderr,
                 "freepath: --medium '%s' is none of cloud, blobs, gaussians, "
                 "'shell (VDB)'\n",
                 only.c_str());
    std::filesystem::remove_all(files);
    return 2;
  }
  for (Medium& m : media) {
    if (!m.file.empty()) continue;
    m.file = (files / ("freepath_" + m.name + ".vdb")).string();
    writeDenseVdb(m.data.block, m.file, "density");
  }
  const std::string columns =
      "part,medium,estimator,cell,bias,bias_se,mse,lookups_per_path,tentative_per_path,"
      "dda_per_path,ns_per_path,efficiency_time,efficiency_work\n";
  for (const Medium& m : media) {
    const DenseVolume& v = m.data.block;
    double sum = 0.0;
    for (float x : v.values) sum += x;
    const float peak = *std::max_element(v.values.begin(), v.values.end());
    std::printf("\n%s: %d×%d×%d voxels, max/mean density %.0f\n", m.name.c_str(), v.size.x,
                v.size.y, v.size.z, peak / (sum / static_cast<double>(v.values.size())));
  }
  if (parts.find('a') != std::string::npos) {
    std::printf("\n### (a) Transmittance (%d chords, %d estimates per row)\n\n%s", kChords,
                2 * kSamples, kHeader);
    std::ofstream tcsv(out / "freepath_transmittance.csv");
    tcsv << columns;
    for (const Medium& m : media) transmittance(m, tcsv);
  }
  if (parts.find('b') != std::string::npos) {
    std::printf("\n### (b) Distance sampling (escape indicator against exp(−τ))\n\n%s", kHeader);
    std::ofstream dcsv(out / "freepath_distance.csv");
    dcsv << columns;
    for (const Medium& m : media) distances(m, dcsv);
  }
  if (parts.find('c') == std::string::npos) {
    std::filesystem::remove_all(files);
    return 0;
  }

  std::printf(
      "\n### (c) Multiple-scattering image (%d×%d, %d paths per pixel, 4 seeds, the median "
      "time of %d renders)\n\n"
      "| medium | sampler, camera / shadow transmittance | pixel variance | of T | volume pass ms "
      "| "
      "look-ups + DDA / pixel | efficiency ÷ woodcock, ratio / ratio (time) | (work) |\n"
      "|---|---|---|---|---|---|---|---|\n",
      size.width, size.height, size.paths, repeat);
  std::ofstream icsv(out / "freepath_image.csv");
  icsv << "medium,sampler,variance,variance_t,ms,work_per_pixel,efficiency_time,efficiency_work\n";
  struct Case {
    const char *sampler, *camera, *shadow;
    int every;    // volume.transmittance_every (0: the estimator's default)
    bool forced;  // volume.forced_collision
  };
  // The base: Woodcock as the issue measured it, plain delta tracking, T at every sample.
  std::vector<Case> all = {{"woodcock", "ratio", "ratio", 0, false},
                           {"woodcock", "ratio", "ratio", 16, false},
                           {"majorant-grid", "ratio", "ratio", 0, true},
                           {"majorant-grid", "unbiased-raymarch", "ratio", 0, true},
                           {"majorant-grid", "unbiased-raymarch", "ratio", 1, true},
                           {"majorant-grid", "unbiased-raymarch", "unbiased-raymarch", 0, true},
                           {"majorant-grid", "residual", "residual", 0, true},
                           {"majorant-grid", "unbiased-raymarch", "track-length", 0, true},
                           {"woodcock", "ratio", "ratio", 0, true},
                           {"majorant-grid", "unbiased-raymarch", "ratio", 0, false}};
  std::vector<Case> chosen;  // --cases: indices into `all`, the first the base of the ratios
  for (char c : cases)
    if (c >= '0' && c < '0' + static_cast<int>(all.size())) chosen.push_back(all[c - '0']);
  for (const Medium& m : media) {
    // Every case rendered `repeat` times, the cases taken in turn each time (the VM's speed
    // drifts over minutes): each case's time is the median of its renders (its images are the
    // same every time: the seeds are fixed).
    std::vector<ImageRow> rows;
    std::vector<std::vector<double>> times(chosen.size());
    for (int rep = 0; rep < repeat; ++rep)
      for (std::size_t i = 0; i < chosen.size(); ++i) {
        const Case& c = chosen[i];
        ImageRow r = image(m, c.sampler, c.camera, c.shadow, c.every, c.forced, size);
        times[i].push_back(r.ms);
        if (rep > 0) continue;
        VolumeSettings named;
        named.transmittance = kTransmittanceEstimators.parse(c.camera);
        named.transmittanceEvery = c.every;
        r.sampler += ", camera T every " + std::to_string(named.cameraTransmittanceEvery()) +
                     (c.forced ? ", forced" : ", plain");
        rows.push_back(r);
      }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      std::sort(times[i].begin(), times[i].end());
      const std::size_t n = times[i].size();
      rows[i].ms = n % 2 ? times[i][n / 2] : 0.5 * (times[i][n / 2 - 1] + times[i][n / 2]);
    }
    const ImageRow& base = rows[0];
    for (const ImageRow& r : rows) {
      const double et = 1.0 / (r.variance * r.ms), ew = 1.0 / (r.variance * r.work);
      std::printf("| %s | %s | %.3g | %.3g | %.1f | %.0f | %.2f× | %.2f× |\n", m.name.c_str(),
                  r.sampler.c_str(), r.variance, r.varianceT, r.ms, r.work,
                  et * base.variance * base.ms, ew * base.variance * base.work);
      icsv << "\"" << m.name << "\",\"" << r.sampler << "\"," << r.variance << "," << r.varianceT
           << "," << r.ms << "," << r.work << "," << et << "," << ew << "\n";
    }
  }
  std::filesystem::remove_all(files);
  std::printf("\ncsv: %s/freepath_{transmittance,distance,image}.csv\n", out.c_str());
  return 0;
}
