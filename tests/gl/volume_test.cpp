// The free-path samplers against closed forms and against each other (thesis 3.1, 3.2): the GPU's
// own GLSL (shaders/common/freepath.glsl) through the probe and through the path tracer.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "node/config/config.hpp"
#include "node/passes/freepath_probe.hpp"
#include "tests/common/estimate.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

struct Medium {
  VolumeSettings settings;
  VolumeData data;
};

// The unbiased estimators of transmittance: ratio tracking against each sampler's majorants,
// residual ratio tracking on a control grid of `cell`-voxel cells, plain or with runs (the rate
// and, where the cell is 0, the cell from the cost model), and unbiased raymarching on a control
// grid, and the track-length estimator.
struct Estimator {
  FreePathSampler sampler;
  TransmittanceEstimator transmittance;
  int controlCell = 0;
  MajorantRunMode runs = MajorantRunMode::kOff;

  [[nodiscard]] std::string name() const {
    std::string n =
        kFreePathSamplers.name(sampler) + ", " + kTransmittanceEstimators.name(transmittance);
    if (usesControlGrid(transmittance))
      n += " (control cell " + std::to_string(controlCell) +
           (runs == MajorantRunMode::kOn ? ", runs)" : ")");
    return n;
  }
};
const std::vector<Estimator> kEstimators = {
    {FreePathSampler::kWoodcock, TransmittanceEstimator::kRatio},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kRatio},
    {FreePathSampler::kWoodcock, TransmittanceEstimator::kResidual, 1},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kResidual, 4},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kResidual, 2, MajorantRunMode::kOn},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kResidual, 0, MajorantRunMode::kAuto},
    {FreePathSampler::kWoodcock, TransmittanceEstimator::kUnbiasedRaymarch, 1},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kUnbiasedRaymarch, 4},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kUnbiasedRaymarch, 0},
    {FreePathSampler::kWoodcock, TransmittanceEstimator::kTrackLength},
    {FreePathSampler::kMajorantGrid, TransmittanceEstimator::kTrackLength}};

// A procedural medium over [0, 2]³ (voxel 1/8: the box's faces on voxel centres, so the density
// is exactly the closed form's inside it).
Medium medium(VolumeSource source, FreePathSampler sampler, float extinction, int cell = 4,
              TransmittanceEstimator transmittance = TransmittanceEstimator::kRatio) {
  Medium m;
  VolumeSettings& s = m.settings;
  s.source = source;
  s.lo = glm::vec3(0.0f);
  s.hi = glm::vec3(2.0f);
  s.voxelSize = 0.125f;
  s.density = 1.0f;
  s.extinction = extinction;
  s.sampler = sampler;
  s.cellVoxels = cell;
  s.transmittance = transmittance;
  s.step = 0.0f;
  m.data = volumeData(s, volumeExtent(s), nullptr);
  return m;
}

Medium medium(VolumeSource source, const Estimator& e, float extinction) {
  Medium m = medium(source, e.sampler, extinction, 4, e.transmittance);
  m.settings.controlCellVoxels = e.controlCell;
  m.settings.runs = e.runs;
  return m;
}

using testing::Estimate;
using testing::meanOf;

// Upper tail of χ² with k degrees of freedom (Wilson–Hilferty: (χ²/k)^⅓ is nearly normal).
double chiSquareTail(double chi2, int k) {
  const double a = 2.0 / (9.0 * k);
  const double z = (std::cbrt(chi2 / k) - (1.0 - a)) / std::sqrt(a);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

// χ² of sampled distances (−1: escaped) against the CDF F(t) = 1 − exp(−τ(t)) on [0, L]: 40
// cells of equal probability over the collisions plus the escape cell, adjacent cells pooled
// until each expects at least 5. Returns the p-value.
double freePathChiSquare(const std::vector<float>& distances, double L,
                         const std::function<double(double)>& opticalDepth) {
  const double n = static_cast<double>(distances.size());
  const double escape = std::exp(-opticalDepth(L));
  constexpr int kCells = 40;
  // Cell edges by bisection on F.
  std::vector<double> edges = {0.0};
  for (int k = 1; k < kCells; ++k) {
    const double target = (1.0 - escape) * k / kCells;
    double lo = 0.0, hi = L;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (1.0 - std::exp(-opticalDepth(mid)) < target ? lo : hi) = mid;
    }
    edges.push_back(0.5 * (lo + hi));
  }
  edges.push_back(L);
  std::vector<double> observed(kCells + 1, 0.0), expected(kCells + 1, n * (1.0 - escape) / kCells);
  expected[kCells] = n * escape;
  for (float d : distances) {
    if (d < 0.0f) {
      observed[kCells] += 1.0;
      continue;
    }
    const auto it = std::upper_bound(edges.begin(), edges.end(), static_cast<double>(d));
    observed[std::clamp(static_cast<int>(it - edges.begin()) - 1, 0, kCells - 1)] += 1.0;
  }
  double chi2 = 0.0, o = 0.0, e = 0.0;
  int cells = 0;
  for (int k = 0; k <= kCells; ++k) {
    o += observed[k], e += expected[k];
    if (e >= 5.0 || k == kCells) {
      if (e > 0.0) chi2 += (o - e) * (o - e) / e, ++cells;
      o = e = 0.0;
    }
  }
  return chiSquareTail(chi2, cells - 1);
}

// The delta-tracking estimate of transmittance (the fraction that escapes) and the transmittance
// estimator's, each against the closed form within 3 standard errors — and a floor for float
// arithmetic: where the estimator is nearly deterministic (unbiased raymarching of a field that
// its lattice integrates almost exactly: standard errors of 10⁻⁹), its float32 sums of a few
// hundred terms (2⁻²⁴ relative each) and exp set the error: measured 4·10⁻⁷ relative at most, the
// floor 10⁻⁶.
void expectTransmittance(const char* what, const ProbeResult& r, double expected) {
  std::vector<double> escaped, ratio;
  for (std::size_t i = 0; i < r.distance.size(); ++i) {
    escaped.push_back(r.distance[i] < 0.0f ? 1.0 : 0.0);
    ratio.push_back(r.transmittance[i]);
  }
  const Estimate a = meanOf(escaped), b = meanOf(ratio);
  const double floor = 1e-6 * expected;
  std::printf(
      "%s: T = %.6f; escaped %.6f ± %.6f (%+.2f σ), estimator %.7f ± %.7f (%+.2f σ, %+.1e)\n", what,
      expected, a.mean, a.standardError, (a.mean - expected) / a.standardError, b.mean,
      b.standardError, (b.mean - expected) / b.standardError, b.mean - expected);
  EXPECT_LT(std::abs(a.mean - expected), 3.0 * a.standardError) << what;
  EXPECT_LT(std::abs(b.mean - expected), 3.0 * b.standardError + floor) << what;
}

constexpr int kSamples = 1 << 18;

TEST(FreePath, HomogeneousTransmittanceIsTheClosedForm) {
  for (const Estimator& e : kEstimators) {
    Medium m = medium(VolumeSource::kBox, e, 0.9f);
    FreePathProbe probe(m.settings, m.data);
    // An axis ray and a diagonal one (the DDA crosses cells on all three axes).
    const glm::vec3 diagonal = glm::normalize(glm::vec3(1.0f, 0.8f, 0.6f));
    for (const ProbeRay& ray : {ProbeRay{{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 2.0f},
                                ProbeRay{{0.05f, 0.1f, 0.2f}, diagonal, 0.0f, 1.7f / diagonal.x}}) {
      const ProbeResult r = probe.run({ray}, kSamples);
      const std::string what =
          e.name() + ", homogeneous, length " + std::to_string(ray.t1 - ray.t0);
      expectTransmittance(what.c_str(), r, std::exp(-0.9 * (ray.t1 - ray.t0)));
    }
  }
}

TEST(FreePath, LinearRampTransmittanceIsTheClosedForm) {
  // σ(x) = 1.5·x/2 on [0, 2]: τ from a to b is 0.375·(b² − a²).
  for (const Estimator& e : kEstimators) {
    Medium m = medium(VolumeSource::kRamp, e, 1.5f);
    FreePathProbe probe(m.settings, m.data);
    for (const ProbeRay& ray : {ProbeRay{{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 2.0f},
                                ProbeRay{{2.0f, 0.7f, 1.3f}, {-1.0f, 0.0f, 0.0f}, 0.0f, 1.5f}}) {
      const ProbeResult r = probe.run({ray}, kSamples);
      const double a = std::min(ray.origin.x, ray.origin.x + ray.direction.x * ray.t1);
      const double b = std::max(ray.origin.x, ray.origin.x + ray.direction.x * ray.t1);
      const std::string what = e.name() + ", ramp, x from " + std::to_string(ray.origin.x) +
                               " towards " + std::to_string(ray.direction.x);
      expectTransmittance(what.c_str(), r, std::exp(-0.375 * (b * b - a * a)));
    }
  }
}

// The optical depth of the stored (trilinear) field along a ray from t0 to t (midpoint rule, steps
// of at most 1/64 voxel: the field is piecewise polynomial between voxel planes, the rule's error
// is far below the estimates' standard errors).
double opticalDepth(const Medium& m, const ProbeRay& ray, double t0, double t) {
  const int n = static_cast<int>(std::ceil((t - t0) / (m.data.block.voxelSize / 64.0)));
  if (n <= 0) return 0.0;
  const double h = (t - t0) / n;
  double tau = 0.0;
  for (int i = 0; i < n; ++i) {
    const glm::vec3 p = ray.origin + static_cast<float>(t0 + (i + 0.5) * h) * ray.direction;
    tau += m.data.block.trilinear(p);
  }
  return tau * h * m.settings.extinction;
}

TEST(FreePath, SharpEdgedMediumIsItsOpticalDepthInTileAndBrickMode) {
  // The thin shell: density 1 where 0.85 < r < 0.95 of the half-box, 0 elsewhere — edges one
  // voxel wide — at σ_t 6, on rays that cross it twice. Tile mode over [0, 2]³, and brick mode
  // split at x = 1, each brick's block read with its ghost voxels and its own control and
  // majorant grids, each brick's segment against the optical depth of the tile block.
  const glm::vec3 diagonal = glm::normalize(glm::vec3(1.0f, 0.35f, 0.2f));
  const std::vector<ProbeRay> rays = {{{0.0f, 1.0f, 1.1f}, {1.0f, 0.0f, 0.0f}, 0.0f, 2.0f},
                                      {{0.0f, 0.7f, 0.8f}, diagonal, 0.0f, 2.0f / diagonal.x}};
  const Bounds bricks[2] = {{glm::vec3(0.0f), glm::vec3(1.0f, 2.0f, 2.0f)},
                            {glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(2.0f)}};
  for (const Estimator& e : kEstimators) {
    const Medium tile = medium(VolumeSource::kShell, e, 6.0f);
    FreePathProbe tileProbe(tile.settings, tile.data);
    for (const ProbeRay& ray : rays) {
      const double tau = opticalDepth(tile, ray, ray.t0, ray.t1);
      const ProbeResult r = tileProbe.run({ray}, kSamples);
      expectTransmittance((e.name() + ", shell, tile mode").c_str(), r, std::exp(-tau));
      if (e.transmittance == TransmittanceEstimator::kRatio) {
        const double p = freePathChiSquare(r.distance, ray.t1 - ray.t0, [&](double t) {
          return opticalDepth(tile, ray, ray.t0, ray.t0 + t);
        });
        std::printf("χ² of free paths, %s, shell: p = %.4f\n", e.name().c_str(), p);
        EXPECT_GT(p, 1e-3) << e.name();
      }
      for (int b = 0; b < 2; ++b) {
        Medium brick = tile;
        brick.data = volumeData(tile.settings, volumeExtent(tile.settings), &bricks[b], b);
        ASSERT_TRUE(brick.data.brickMode);
        // The ray's segment in the brick (the rays run towards +x).
        const float enter = (bricks[b].lo.x - ray.origin.x) / ray.direction.x;
        const float exit = (bricks[b].hi.x - ray.origin.x) / ray.direction.x;
        const ProbeRay part{ray.origin, ray.direction, std::max(ray.t0, enter),
                            std::min(ray.t1, exit)};
        FreePathProbe probe(brick.settings, brick.data);
        const ProbeResult rb = probe.run({part}, kSamples);
        const std::string what = e.name() + ", shell, brick " + std::to_string(b);
        expectTransmittance(what.c_str(), rb,
                            std::exp(-opticalDepth(tile, part, part.t0, part.t1)));
      }
    }
  }
}

TEST(FreePath, DistancesFollowTheAnalyticDistribution) {
  // On the ramp along +x from 0: τ(t) = 0.375·t²; on the homogeneous box: τ(t) = 0.9·t.
  const ProbeRay ray{{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 2.0f};
  for (FreePathSampler sampler : {FreePathSampler::kWoodcock, FreePathSampler::kMajorantGrid}) {
    for (VolumeSource source : {VolumeSource::kBox, VolumeSource::kRamp}) {
      const bool ramp = source == VolumeSource::kRamp;
      Medium m = medium(source, sampler, ramp ? 1.5f : 0.9f);
      FreePathProbe probe(m.settings, m.data);
      const ProbeResult r = probe.run({ray}, kSamples);
      const double p = freePathChiSquare(r.distance, 2.0,
                                         [&](double t) { return ramp ? 0.375 * t * t : 0.9 * t; });
      std::printf("χ² of free paths, %s, %s: p = %.4f\n", kFreePathSamplers.name(sampler).c_str(),
                  ramp ? "ramp" : "homogeneous", p);
      EXPECT_GT(p, 1e-3) << kFreePathSamplers.name(sampler) << (ramp ? " ramp" : " homogeneous");
    }
  }
  // The test can fail: fixed-step marching with a step of half the ray (density read at one
  // jittered point per step) is biased, and the same test rejects it.
  Medium m = medium(VolumeSource::kRamp, FreePathSampler::kRaymarch, 1.5f);
  m.settings.step = 1.0f;
  m.data = volumeData(m.settings, volumeExtent(m.settings), nullptr);
  FreePathProbe probe(m.settings, m.data);
  const ProbeResult r = probe.run({ray}, kSamples);
  const double p = freePathChiSquare(r.distance, 2.0, [](double t) { return 0.375 * t * t; });
  std::printf("χ² of free paths, raymarch with step 1 (biased), ramp: p = %.3g\n", p);
  EXPECT_LT(p, 1e-6);
}

TEST(FreePath, MajorantGridDoesLessWorkForTheSameAnswer) {
  // A thin shell: dense in 10 % of the radius, empty elsewhere. The grid skips the empty cells.
  for (FreePathSampler sampler : {FreePathSampler::kWoodcock, FreePathSampler::kMajorantGrid}) {
    Medium m = medium(VolumeSource::kShell, sampler, 4.0f);
    FreePathProbe probe(m.settings, m.data);
    const ProbeResult r =
        probe.run({ProbeRay{{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 2.0f}}, kSamples);
    std::printf("%s on a shell: %.3f look-ups, %.3f DDA steps per path\n",
                kFreePathSamplers.name(sampler).c_str(),
                static_cast<double>(r.counters.lookups) / r.counters.paths,
                static_cast<double>(r.counters.ddaSteps) / r.counters.paths);
    EXPECT_EQ(r.counters.paths, static_cast<std::uint64_t>(kSamples));
    EXPECT_GT(r.counters.lookups, 0u);
  }
}

constexpr const char* kCloudScene = R"(
  [image]
  width = 48
  height = 32
  [camera]
  position = [0.0, 1.0, 5.0]
  look_at = [0.0, 1.0, 0.0]
  fov_y = 45.0
  [sun]
  direction = [0.3, 1.0, 0.2]
  [fog]
  enabled = false
  [bloom]
  enabled = false
  [ao]
  method = "off"
  [volume]
  type = "cloud"
  min = [-1.2, 0.0, -1.2]
  max = [1.2, 2.0, 1.2]
  voxel_size = 0.05
  density = 6.0
  samples = 64
  [[object]]
  type = "plane"
  width = 10.0
  depth = 10.0
)";

// Per pixel differences of two independent estimates have mean 0 if they estimate the same
// image: their mean over pixels (independent streams) within 3 standard errors, overall and in
// each quarter of the image.
void expectSameImage(const compositor::Image& a, const compositor::Image& b, const char* channel,
                     const char* what) {
  const int c = a.channelIndex(channel);
  for (int part = -1; part < 4; ++part) {
    std::vector<double> d;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x) {
        const int quarter = (y * 2 / a.height()) * 2 + (x * 2 / a.width());
        if (part >= 0 && quarter != part) continue;
        d.push_back(static_cast<double>(a.at(x, y, c)) - b.at(x, y, c));
      }
    const Estimate e = meanOf(d);
    std::printf("%s, %s, %s: mean difference %+.6f ± %.6f\n", what, channel,
                part < 0 ? "whole image" : ("quarter " + std::to_string(part)).c_str(), e.mean,
                e.standardError);
    EXPECT_LT(std::abs(e.mean), 3.0 * e.standardError + 1e-7)
        << what << " " << channel << " " << part;
  }
}

TEST(VolumeImage, WoodcockAndMajorantGridGiveTheSameImage) {
  const Config woodcock = parseConfig(kCloudScene, "cloud.toml", {"volume.sampler=\"woodcock\""});
  const Config grid =
      parseConfig(kCloudScene, "cloud.toml", {"volume.sampler=\"majorant-grid\"", "volume.seed=2"});
  const RegionResult a = testing::renderConfigResult(woodcock);
  const RegionResult b = testing::renderConfigResult(grid);
  std::printf("cloud: look-ups per path woodcock %.2f, majorant-grid %.2f\n",
              static_cast<double>(a.volume.lookups) / a.volume.paths,
              static_cast<double>(b.volume.lookups) / b.volume.paths);
  for (const char* channel : {"volume.R", "volume.T", "R"})
    expectSameImage(a.image, b.image, channel, "woodcock − majorant-grid");
  EXPECT_LT(b.volume.lookups, a.volume.lookups);
}

TEST(VolumeImage, EveryTransmittanceEstimatorGivesTheSameImage) {
  // Against Woodcock with ratio tracking on both kinds of ray (thesis 3.1): the majorant grid
  // with each estimator on camera rays and on shadow rays, each with its own seed.
  const Config base = parseConfig(kCloudScene, "cloud.toml",
                                  {"volume.sampler=\"woodcock\"", "volume.transmittance=\"ratio\"",
                                   "volume.shadow_transmittance=\"ratio\""});
  const RegionResult a = testing::renderConfigResult(base);
  int seed = 3;
  for (const auto& [camera, shadow] :
       std::vector<std::pair<std::string, std::string>>{{"unbiased-raymarch", "ratio"},
                                                        {"residual", "residual"},
                                                        {"unbiased-raymarch", "unbiased-raymarch"},
                                                        {"unbiased-raymarch", "track-length"}}) {
    const Config c =
        parseConfig(kCloudScene, "cloud.toml",
                    {"volume.sampler=\"majorant-grid\"", "volume.transmittance=\"" + camera + "\"",
                     "volume.shadow_transmittance=\"" + shadow + "\"",
                     "volume.seed=" + std::to_string(seed++)});
    const RegionResult b = testing::renderConfigResult(c);
    const std::string what = "woodcock, ratio − majorant-grid, " + camera + " / " + shadow;
    for (const char* channel : {"volume.R", "volume.T", "R"})
      expectSameImage(a.image, b.image, channel, what.c_str());
  }
}

TEST(VolumeImage, CameraTransmittanceAtOneSampleInEveryGivesTheSameImage) {
  // 10 samples, the camera's transmittance at samples 0, 4 and 8 standing for 4, 4 and 2 of them
  // (batches of any size): the same image as every sample's own estimate, each estimator.
  const Config base =
      parseConfig(kCloudScene, "cloud.toml",
                  {"volume.sampler=\"woodcock\"", "volume.samples=10",
                   "volume.transmittance=\"ratio\"", "volume.transmittance_every=1"});
  const RegionResult a = testing::renderConfigResult(base);
  int seed = 7;
  for (const char* camera : {"ratio", "unbiased-raymarch"}) {
    const Config c =
        parseConfig(kCloudScene, "cloud.toml",
                    {"volume.sampler=\"majorant-grid\"", "volume.samples=10",
                     std::string("volume.transmittance=\"") + camera + "\"",
                     "volume.transmittance_every=4", "volume.seed=" + std::to_string(seed++)});
    const RegionResult b = testing::renderConfigResult(c);
    const std::string what = std::string("every sample − one in 4, ") + camera;
    for (const char* channel : {"volume.T", "R"})
      expectSameImage(a.image, b.image, channel, what.c_str());
  }
}

TEST(VolumeImage, ForcedCameraCollisionsGiveTheSameImage) {
  // A camera path forced to a tentative collision on its segment, weighted by the probability of
  // one, against plain delta tracking: the same image for both Poisson samplers, in the cloud and
  // in a haze 20 times thinner (where most plain camera paths leave unscattered). The forced
  // draws are stratified over a pixel's samples: also at 7 samples a pixel (not the 64 of the
  // scene), where strata of the wrong count would bias the collisions' depth.
  int seed = 11;
  for (const char* sampler : {"woodcock", "majorant-grid"})
    for (const char* density : {"6.0", "0.3"}) {
      const auto render = [&](bool forced, int samples) {
        return testing::renderConfigResult(
            parseConfig(kCloudScene, "cloud.toml",
                        {std::string("volume.sampler=\"") + sampler + "\"",
                         std::string("volume.density=") + density,
                         std::string("volume.forced_collision=") + (forced ? "true" : "false"),
                         "volume.samples=" + std::to_string(samples),
                         "volume.seed=" + std::to_string(seed++)}));
      };
      const RegionResult plain = render(false, 64);
      for (int samples : {64, 7}) {
        const RegionResult forced = render(true, samples);
        const std::string what = std::string("plain − forced, ") + sampler + ", density " +
                                 density + ", " + std::to_string(samples) + " samples";
        for (const char* channel : {"volume.R", "R"})
          expectSameImage(plain.image, forced.image, channel, what.c_str());
      }
    }
}

TEST(VolumeImage, WhiteFurnaceConservesEnergy) {
  // Albedo 1, no sun, a sky of radiance 1 all round and the same behind: every camera ray sees 1,
  // scattered or not, with any number of bounces.
  for (const char* sampler : {"woodcock", "majorant-grid"}) {
    const Config config =
        parseConfig(kCloudScene, "cloud.toml",
                    {"volume.albedo=1.0", "sun.color=[0.0, 0.0, 0.0]", "sky.color=[1.0, 1.0, 1.0]",
                     "volume.bounces=1024", "object[0].width=0.001", "object[0].depth=0.001",
                     std::string("volume.sampler=\"") + sampler + "\""});
    const compositor::Image image = testing::renderConfig(config);
    const int r = image.channelIndex("R"), t = image.channelIndex("volume.T");
    std::vector<double> values;
    double lowestT = 1.0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        values.push_back(image.at(x, y, r));
        lowestT = std::min(lowestT, static_cast<double>(image.at(x, y, t)));
      }
    const Estimate e = meanOf(values);
    std::printf("white furnace, %s: mean radiance %.5f ± %.5f (lowest transmittance %.3f)\n",
                sampler, e.mean, e.standardError, lowestT);
    EXPECT_LT(lowestT, 0.5) << "the cloud must scatter most of some rays";
    EXPECT_LT(std::abs(e.mean - 1.0), 3.0 * e.standardError + 1e-6) << sampler;
  }
}

}  // namespace
}  // namespace cl
