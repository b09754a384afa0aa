// bench/freepath: the work of free-path sampling per path (thesis 3.1 against 3.2) on the GPU's own
// sampler code (shaders/common/freepath.glsl, through the probe): density look-ups, tentative
// collisions and DDA steps per path, and the dispatch's time, for Woodcock tracking against one
// global majorant and for the majorant grid at cell sizes 1–32 voxels, with plain cells and with
// runs of cells (one DDA step a run), and the cost model's choice.
// Beside them the ideal: over the same chords, the optical depth of the majorant over that of the
// medium (tentative collisions per real one, were every path to cross its whole chord).
// Two media: an fBm cloud, squared (max/mean ≥ 20 over its box), and dense small blobs in a thin
// haze.
//   build/bench/freepath [OUT folder]     writes OUT/freepath.csv and prints a Markdown table
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "mpi/environment.hpp"
#include "node/gl/egl_context.hpp"
#include "node/passes/freepath_probe.hpp"
#include "node/scene/majorant_grid.hpp"
#include "node/scene/volume_data.hpp"

namespace {

using namespace cl;

struct Medium {
  std::string name;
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

// 24 dense blobs (radius 3 voxels, density 40) in a haze of density 0.05, 128³ voxels over 4³.
Medium blobs() {
  Medium m;
  m.name = "blobs";
  VolumeSettings& s = m.settings;
  s.source = VolumeSource::kBox;
  s.extinction = 1.0f;
  DenseVolume& v = m.data.block;
  v.size = glm::ivec3(130);
  v.voxelSize = 4.0f / 128.0f;
  v.origin = glm::vec3(-2.0f);
  v.first = glm::ivec3(-1);
  v.values.assign(static_cast<std::size_t>(130) * 130 * 130, 0.05f);
  Lcg uniform{12345};
  for (int b = 0; b < 24; ++b) {
    const glm::vec3 c(8 + uniform() * 112, 8 + uniform() * 112, 8 + uniform() * 112);
    for (int k = 0; k < 130; ++k)
      for (int j = 0; j < 130; ++j)
        for (int i = 0; i < 130; ++i) {
          const glm::vec3 d = glm::vec3(i, j, k) - c;
          if (d.x * d.x + d.y * d.y + d.z * d.z <= 9.0f)
            v.values[(static_cast<std::size_t>(k) * 130 + j) * 130 + i] = 40.0f;
        }
  }
  m.data.whole.extend(v.origin - v.voxelSize);
  m.data.whole.extend(v.origin + 129.0f * v.voxelSize);
  m.data.traced = m.data.whole;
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

// ∫σ and ∫m along the chords (midpoint rule, a quarter voxel), in optical depth.
struct Depths {
  double medium = 0.0, majorant = 0.0;
};
Depths chordDepths(const Medium& m, const std::vector<ProbeRay>& rays, int cellVoxels) {
  const DenseVolume& v = m.data.block;
  const float globalMax = *std::max_element(v.values.begin(), v.values.end());
  MajorantGrid grid;
  if (cellVoxels > 0) grid = buildMajorantGrid(v, cellVoxels);
  Depths d;
  const float h = 0.25f * v.voxelSize;
  for (const ProbeRay& r : rays)
    for (float t = r.t0 + 0.5f * h; t < r.t1; t += h) {
      const glm::vec3 p = r.origin + t * r.direction;
      d.medium += v.trilinear(p) * h;
      if (cellVoxels > 0) {
        const glm::ivec3 c = grid.cellOf(v.toStored(p));
        d.majorant += grid.at(c.x, c.y, c.z) * h;
      } else {
        d.majorant += globalMax * h;
      }
    }
  d.medium *= m.settings.extinction, d.majorant *= m.settings.extinction;
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  mpi::Environment environment(argc, argv);
  const std::filesystem::path out = argc > 1 ? argv[1] : "bench/results";
  std::filesystem::create_directories(out);
  gl::EglContext context({0, false});
  std::printf("GL: %s\n", context.info().renderer.c_str());
  std::ofstream csv(out / "freepath.csv");
  csv << "medium,sampler,cell_voxels,lookups_per_path,tentative_per_path,dda_per_path,"
         "tentative_per_real,ideal_tentative_per_real,ms,mean_transmittance\n";
  std::printf(
      "\n| medium | sampler | cell | look-ups/path | tentative/path | DDA steps/path | "
      "tentative/real | ideal ∫m/∫σ | ms | look-ups ÷ | time ÷ |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  constexpr int kSamples = 1 << 19;
  for (const Medium& base : {cloud(), blobs()}) {
    const DenseVolume& v = base.data.block;
    double sum = 0.0;
    for (float x : v.values) sum += x;
    const double mean = sum / static_cast<double>(v.values.size());
    const float peak = *std::max_element(v.values.begin(), v.values.end());
    const MajorantChoice chosen = chooseMajorant(v, base.settings.extinction * v.voxelSize);
    std::printf(
        "\n%s: %d×%d×%d voxels, max/mean density %.1f, cost model's choice %d-voxel cells%s\n",
        base.name.c_str(), v.size.x, v.size.y, v.size.z, peak / mean, chosen.cellVoxels,
        chosen.runs ? " with runs" : "");
    const std::vector<ProbeRay> rays = chords(base.data.traced, 4096);
    double woodcockLookups = 0.0, woodcockMs = 0.0;
    // Woodcock, then every cell size with plain cells and with runs.
    std::vector<std::pair<int, bool>> rows = {{0, false}};
    for (int cell : {1, 2, 4, 8, 16, 32})
      rows.push_back({cell, false}), rows.push_back({cell, true});
    for (auto [cell, runs] : rows) {
      Medium m = base;
      m.settings.sampler = cell == 0 ? FreePathSampler::kWoodcock : FreePathSampler::kMajorantGrid;
      m.settings.cellVoxels = std::max(cell, 1);
      m.settings.runs = runs ? MajorantRunMode::kOn : MajorantRunMode::kOff;
      FreePathProbe probe(m.settings, m.data);
      (void)probe.run(rays, 1 << 16);  // warm-up (shader compilation, first touch)
      ProbeResult best;
      for (int rep = 0; rep < 2; ++rep) {
        ProbeResult r = probe.run(rays, kSamples, 1 + rep);
        if (rep == 0 || r.milliseconds < best.milliseconds) best = std::move(r);
      }
      const VolumeCounters& c = best.counters;
      const double paths = static_cast<double>(c.paths);
      // The probe traces each path's free path and its transmittance: look-ups per path are
      // the free-path sampler's (tentative collisions) plus ratio tracking's.
      const double lookups = static_cast<double>(c.lookups) / paths;
      const double tentative = static_cast<double>(c.tentative) / paths;
      const double dda = static_cast<double>(c.ddaSteps) / paths;
      const double perReal =
          static_cast<double>(c.tentative) / std::max<double>(c.realCollisions, 1);
      const Depths depth = chordDepths(m, rays, cell);
      const double meanT =
          std::accumulate(best.transmittance.begin(), best.transmittance.end(), 0.0) / kSamples;
      if (cell == 0) woodcockLookups = lookups, woodcockMs = best.milliseconds;
      const std::string sampler =
          cell == 0 ? "woodcock" : (runs ? "majorant-grid, runs" : "majorant-grid");
      const bool isChoice = cell == chosen.cellVoxels && runs == chosen.runs;
      const std::string cellText =
          cell == 0 ? "—" : std::to_string(cell) + (isChoice ? " (model)" : "");
      std::printf("| %s | %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f× | %.1f× |\n",
                  base.name.c_str(), sampler.c_str(), cellText.c_str(), lookups, tentative, dda,
                  perReal, depth.majorant / depth.medium, best.milliseconds,
                  woodcockLookups / lookups, woodcockMs / best.milliseconds);
      csv << base.name << "," << (runs ? "majorant-grid-runs" : sampler) << "," << cell << ","
          << lookups << "," << tentative << "," << dda << "," << perReal << ","
          << depth.majorant / depth.medium << "," << best.milliseconds << "," << meanT << "\n";
    }
  }
  std::printf("\n%d paths per row (%d chords), best of 2 dispatches; csv: %s\n", kSamples, 4096,
              (out / "freepath.csv").c_str());
  return 0;
}
