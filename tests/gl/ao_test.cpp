// The ambient pass against geometry whose obscurance is known in closed form or by quadrature,
// for every method; and the Embree reference against the same geometry.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "node/app/config_file.hpp"
#include "node/config/config.hpp"
#include "node/reference/ao_reference.hpp"
#include "node/reference/embree_scene.hpp"
#include "node/reference/image_metrics.hpp"
#include "tests/gl/gl_environment.hpp"
#include "tests/gl/render_helpers.hpp"

namespace cl {
namespace {

const char* const kMethods[] = {"uniform", "importance", "vao", "vao-slope", "gtao"};

Config withAo(const std::string& toml, const std::string& method, int samples, bool raw,
              std::vector<std::string> overrides = {}) {
  for (std::string o :
       {"ao.method=\"" + method + "\"", "ao.samples=" + std::to_string(samples),
        std::string(raw ? "ao.interleave=1" : "ao.interleave=4"),
        std::string(raw ? "ao.blur=0" : "ao.blur=2"), std::string("ao.max_screen_radius=0.5")})
    overrides.push_back(std::move(o));
  return parseConfig(toml, "ao_test.toml", overrides);
}

// World position of pixel (x, y) from its view depth.
glm::dvec3 worldAt(const Config& config, const compositor::Image& image, int x, int y) {
  const CameraMatrices cam = cameraMatrices(config.camera, config.image.width, config.image.height);
  const glm::dvec3 eye(cam.inverseView[3]);
  return eye + testing::pixelRay(config, x, y) * static_cast<double>(image.at(x, y, 4));
}

compositor::Image reference(const Config& config) {
  const Scene scene = buildScene(config);
  Renderer renderer(config, scene, scene.bounds);
  const compositor::Fragment gbuffer = renderer.renderGBufferFragment();
  const EmbreeScene rays(scene);
  AoReferenceSettings settings;
  settings.threads = 2;
  return referenceAo(config, rays, gbuffer, {0, 0, config.image.width, config.image.height},
                     settings);
}

constexpr const char* kOpenPlane = R"(
  [image]
  width = 160
  height = 100
  [camera]
  position = [0.0, 2.0, 0.0]
  look_at = [0.0, 0.0, -4.0]
  fov_y = 60.0
  [ao]
  radius = 1.0
  [[object]]
  type = "plane"
  width = 400.0
  depth = 400.0
)";

TEST(Ambient, OpenPlaneIsUnoccludedForEveryMethod) {
  // Open plane: nothing within R, obscurance must be 1. Every method meets each texel's tangent
  // plane at the sample's exact position, so it gives 1 at every pixel (GTAO too: its slices are
  // normalised by their unoccluded arcs).
  // With the second layer too (nothing behind the plane faces away: R thick along its normal).
  for (const char* method : kMethods)
    for (int mode = 0; mode < 3; ++mode) {
      const bool raw = mode != 1, layers = mode == 2;
      if (layers && (std::string(method) == "vao" || std::string(method) == "gtao")) continue;
      Config config = withAo(kOpenPlane, method, 16, raw);
      config.ao.secondLayer = layers;
      const compositor::Image image = testing::renderConfig(config);
      const int ao = image.channelIndex("ao");
      double sum = 0.0, lowest = 1.0;
      int n = 0;
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
          if (!std::isfinite(image.at(x, y, 4)) || image.at(x, y, 4) > 20.0f) continue;
          sum += image.at(x, y, ao);
          lowest = std::min(lowest, static_cast<double>(image.at(x, y, ao)));
          ++n;
        }
      ASSERT_GT(n, 4000);
      std::printf("open plane, %s (%s%s): mean O %.6f, lowest %.6f over %d pixels\n", method,
                  raw ? "raw" : "pipeline", layers ? ", two layers" : "", sum / n, lowest, n);
      EXPECT_GE(sum / n, 0.9999) << method;
      EXPECT_GE(lowest, 0.999) << method;
    }
  // The reference sees no occluder at all: exactly 1.
  const compositor::Image ref = reference(withAo(kOpenPlane, "importance", 16, true));
  for (int y = 0; y < ref.height(); ++y)
    for (int x = 0; x < ref.width(); ++x) {
      ASSERT_EQ(ref.at(x, y, ref.channelIndex("ao")), 1.0f);
      ASSERT_EQ(ref.at(x, y, ref.channelIndex("volume")), 1.0f);
      ASSERT_EQ(ref.at(x, y, ref.channelIndex("transfer.G")), 1.0f);
    }
}

// A floor (y = 0) meeting a wall whose face is the plane x = 0, seen nearly head-on.
constexpr const char* kConcaveEdge = R"(
  [image]
  width = 200
  height = 120
  [camera]
  position = [5.0, 1.6, 0.0]
  look_at = [0.0, 0.4, 0.0]
  fov_y = 50.0
  [ao]
  radius = 1.0
  falloff_exponent = 0.5
  [[object]]
  type = "plane"
  width = 40.0
  depth = 40.0
  [[object]]
  type = "box"
  size = [2.0, 6.0, 40.0]
  translate = [-1.0, 3.0, 0.0]
)";

// Cosine-weighted obscurance of a floor point at distance s from the wall, by quadrature:
// O(s) = (1/π)∫ μ(d(ω)) cos θ dω, d = s / (−ω_x) towards the wall, μ(d) = min(1, (d/R)^p).
double edgeObscuranceQuadrature(double s, double R, double p) {
  constexpr int kTheta = 400, kPhi = 800;
  const double pi = 3.14159265358979;
  double sum = 0.0;
  for (int i = 0; i < kTheta; ++i) {
    const double theta = (i + 0.5) / kTheta * pi / 2;
    for (int j = 0; j < kPhi; ++j) {
      const double phi = (j + 0.5) / kPhi * 2 * pi;
      const double wx = std::sin(theta) * std::cos(phi);
      double mu = 1.0;
      if (wx < 0.0) {
        const double d = s / -wx;
        mu = d >= R ? 1.0 : std::pow(d / R, p);
      }
      sum += mu * std::cos(theta) * std::sin(theta);
    }
  }
  return sum * (pi / 2 / kTheta) * (2 * pi / kPhi) / pi;
}

// The same from a table of 601 values over [0, 1.2 R], linearly interpolated (the quadrature per
// pixel would take most of the test's time; the table's interpolation error is below 1e-4).
double edgeObscurance(double s, double R, double p) {
  static std::vector<double> table;
  static double tableR = 0.0, tableP = 0.0;
  constexpr int kEntries = 601;
  if (table.empty() || tableR != R || tableP != p) {
    table.resize(kEntries);
    for (int i = 0; i < kEntries; ++i)
      table[i] = edgeObscuranceQuadrature(1.2 * R * i / (kEntries - 1), R, p);
    tableR = R, tableP = p;
  }
  const double at = std::clamp(s / (1.2 * R), 0.0, 1.0) * (kEntries - 1);
  const int i = std::min(static_cast<int>(at), kEntries - 2);
  return table[i] + (at - i) * (table[i + 1] - table[i]);
}

// Free fraction of a sphere of radius R whose centre is s from the wall plane: one minus the cap
// beyond it, (1 − t)²(2 + t)/4 with t = s/R. It is the answer for the tangent sphere (centre R
// above the floor) and for the classic sphere centred on the floor point (2 × the free half).
double edgeVolume(double s, double R) {
  const double t = s / R;
  return t >= 1.0 ? 1.0 : 1.0 - (1.0 - t) * (1.0 - t) * (2.0 + t) / 4.0;
}

struct EdgeError {
  double meanAbs = 0.0, bias = 0.0;
  int pixels = 0;
};

// The edge's two faces: the floor (normal +y, distance to the wall along x) and the wall
// (normal +x, distance to the floor along y). By symmetry both have the same O(s).
enum class EdgeFace { kFloor, kWall };

// Pixels of a face 0.02 R to 1.2 R from the other (and that `keep` keeps), against expected(s).
template <class F>
EdgeError edgeError(const Config& config, const compositor::Image& image, const char* channel,
                    F&& expected, EdgeFace face = EdgeFace::kFloor,
                    const std::function<bool(int, int)>& keep = {}) {
  EdgeError e;
  const bool floor = face == EdgeFace::kFloor;
  const int c = image.channelIndex(channel);
  const int nc = image.channelIndex(floor ? "normal.Y" : "normal.X");
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      if (!std::isfinite(image.at(x, y, 4)) || image.at(x, y, nc) < 0.99f) continue;
      if (keep && !keep(x, y)) continue;
      const glm::dvec3 at = worldAt(config, image, x, y);
      const double s = floor ? at.x : at.y;
      if (s < 0.02 || s > 1.2) continue;
      const double d = image.at(x, y, c) - expected(s);
      e.meanAbs += std::abs(d), e.bias += d, ++e.pixels;
    }
  if (e.pixels > 0) e.meanAbs /= e.pixels, e.bias /= e.pixels;
  return e;
}

TEST(Ambient, ConcaveEdgeGivesTheValueItsGeometryFixes) {
  // 90° concave edge: the point methods and GTAO estimate the cosine-weighted obscurance
  // (quadrature), the volumetric ones the free fraction of their sphere (closed form).
  // Bound 0.03 on the mean error at N = 256. Measured: uniform 0.0060, importance 0.0034,
  // vao-slope 0.0042; vao 0.024 — its lines run parallel to the view axis while the depth
  // buffer is read along pixel rays, so near the corner a line meets the wall before the floor
  // that its texel shows.
  const double R = 1.0, p = 0.5;
  for (const char* method : {"uniform", "importance", "vao", "vao-slope", "gtao"}) {
    const bool volumetric = std::string(method).rfind("vao", 0) == 0;
    const Config config = withAo(kConcaveEdge, method, 256, true);
    const compositor::Image image = testing::renderConfig(config);
    const EdgeError e = edgeError(config, image, "ao", [&](double s) {
      return volumetric ? edgeVolume(s, R) : edgeObscurance(s, R, p);
    });
    std::printf("concave edge, %s (N = 256): mean |error| %.4f, bias %+.4f over %d pixels\n",
                method, e.meanAbs, e.bias, e.pixels);
    ASSERT_GT(e.pixels, 1000);
    EXPECT_LT(e.meanAbs, 0.03) << method;
  }
  // The reference against the same values: its own error target is a 0.01 half-width per pixel.
  const Config config = withAo(kConcaveEdge, "importance", 16, true);
  const compositor::Image ref = reference(config);
  compositor::Image depth = testing::renderConfig(config);  // Z and normal for the pixel filter
  for (int y = 0; y < ref.height(); ++y)
    for (int x = 0; x < ref.width(); ++x) {
      depth.at(x, y, depth.channelIndex("ao")) = ref.at(x, y, ref.channelIndex("ao"));
      depth.at(x, y, depth.channelIndex("transfer.R")) = ref.at(x, y, ref.channelIndex("volume"));
    }
  const EdgeError o =
      edgeError(config, depth, "ao", [&](double s) { return edgeObscurance(s, R, p); });
  const EdgeError v =
      edgeError(config, depth, "transfer.R", [&](double s) { return edgeVolume(s, R); });
  std::printf(
      "concave edge, Embree reference: obscurance mean |error| %.4f (bias %+.4f), volume "
      "%.4f (bias %+.4f)\n",
      o.meanAbs, o.bias, v.meanAbs, v.bias);
  EXPECT_LT(o.meanAbs, 0.005);
  EXPECT_LT(std::abs(o.bias), 0.002);
  EXPECT_LT(v.meanAbs, 0.005);
  EXPECT_LT(std::abs(v.bias), 0.002);
}

TEST(Ambient, SecondLayerHoldsTheWallAboveAGrazingFloor) {
  // The same edge, its wall: a wall point h above the floor has the floor point's O(h). The
  // floor is seen at a grazing angle (about 13° here), so a sample below it projects onto a floor
  // texel far nearer along the view axis: the range check (surfaces at most R thick along the
  // view axis) frees it and the wall reads too open. The second layer shows that nothing behind
  // the floor faces away from the eye — the floor is solid below — and the tests count those
  // samples occluded. The floor's pixels must keep their values with it (the wall is a box: its
  // back faces end it). One test a direction (ao.steps = 1): the thickness alone; then the
  // defaults (two layers and the march).
  const double R = 1.0, p = 0.5;
  for (const char* method : {"uniform", "importance", "vao-slope"}) {
    const bool volumetric = std::string(method) == "vao-slope";
    auto expected = [&](double s) {
      return volumetric ? edgeVolume(s, R) : edgeObscurance(s, R, p);
    };
    EdgeError wall[3], floor[3];
    for (int layer = 0; layer < 3; ++layer) {
      // The concave edge's scene, the camera low and far: the floor at the crease seen at 6°.
      Config config = withAo(kConcaveEdge, method, 256, true,
                             {"camera.position=[8.0, 0.85, 0.0]", "camera.look_at=[0.0, 0.5, 0.0]",
                              "camera.fov_y=40.0"});
      config.ao.secondLayer = layer >= 1;
      if (layer < 2) config.ao.steps = 1;
      const compositor::Image image = testing::renderConfig(config);
      wall[layer] = edgeError(config, image, "ao", expected, EdgeFace::kWall);
      floor[layer] = edgeError(config, image, "ao", expected, EdgeFace::kFloor);
      ASSERT_GT(wall[layer].pixels, 1000);
    }
    std::printf(
        "concave edge, %s (N = 256), wall: mean |error| %.4f (bias %+.4f) one layer, %.4f (bias "
        "%+.4f) two layers, %.4f (bias %+.4f) the defaults; floor %.4f / %.4f / %.4f\n",
        method, wall[0].meanAbs, wall[0].bias, wall[1].meanAbs, wall[1].bias, wall[2].meanAbs,
        wall[2].bias, floor[0].meanAbs, floor[1].meanAbs, floor[2].meanAbs);
    EXPECT_LT(wall[1].meanAbs, 0.03) << method;
    EXPECT_LT(wall[1].meanAbs, 0.5 * wall[0].meanAbs) << method;
    EXPECT_LT(floor[1].meanAbs, 0.03) << method;
    EXPECT_LT(wall[2].meanAbs, 0.03) << method;
    EXPECT_LT(floor[2].meanAbs, 0.03) << method;
  }
}

TEST(Ambient, SecondLayerSeesTheCreaseBehindAColumn) {
  // The same edge with a column 2.35 m in front of the wall, between it and the camera: beside
  // the column's silhouette, samples of the wall and floor near the crease project onto the
  // column, whose solid ends (its back faces) long before the crease behind it. Taken as free,
  // they make the crease read too open there. The second layer's next surfaces show where the
  // hidden crease's solid begins behind the column. The pixels beside the column (within 16
  // columns of it on their row, more than R from it) against the closed form.
  const double R = 1.0, p = 0.5;
  EdgeError beside[2];
  for (int layer = 0; layer < 2; ++layer) {
    Config config = withAo(std::string(kConcaveEdge) +
                               "[[object]]\ntype = \"box\"\nsize = [0.3, 3.0, 0.3]\n"
                               "translate = [2.5, 1.5, 0.0]\n",
                           "importance", 256, true, {"ao.steps=1"});
    config.ao.secondLayer = layer == 1;
    const compositor::Image image = testing::renderConfig(config);
    auto column = [&](int x, int y) {
      if (!std::isfinite(image.at(x, y, 4))) return false;
      return worldAt(config, image, x, y).x > 2.3;
    };
    auto besideColumn = [&](int x, int y) {
      if (column(x, y)) return false;
      for (int dx = -16; dx <= 16; ++dx)
        if (x + dx >= 0 && x + dx < image.width() && column(x + dx, y)) return true;
      return false;
    };
    auto expected = [&](double s) { return edgeObscurance(s, R, p); };
    const EdgeError floor =
        edgeError(config, image, "ao", expected, EdgeFace::kFloor, besideColumn);
    const EdgeError wall = edgeError(config, image, "ao", expected, EdgeFace::kWall, besideColumn);
    EdgeError& e = beside[layer];
    e.pixels = floor.pixels + wall.pixels;
    if (e.pixels > 0) {
      e.meanAbs = (floor.meanAbs * floor.pixels + wall.meanAbs * wall.pixels) / e.pixels;
      e.bias = (floor.bias * floor.pixels + wall.bias * wall.pixels) / e.pixels;
    }
    ASSERT_GT(e.pixels, 300);
  }
  std::printf(
      "crease behind a column (importance, N = 256), %d pixels beside it: mean |error| %.4f "
      "(bias %+.4f) one layer, %.4f (bias %+.4f) two layers\n",
      beside[1].pixels, beside[0].meanAbs, beside[0].bias, beside[1].meanAbs, beside[1].bias);
  EXPECT_LT(beside[1].meanAbs, 0.01);
  EXPECT_LT(beside[1].meanAbs, 0.5 * beside[0].meanAbs);
}

TEST(Ambient, MarchBlocksTheRayThroughAThinWall) {
  // The concave edge with a wall 3 cm thick: the floor's obscurance is the same O(s) (the first
  // hit along a ray is on the wall's face however thin it is), but most points a test reaches
  // behind the wall lie beyond its back faces and are free — the ray to them is not. Marching
  // the tests outwards along each direction (ao.steps) blocks a direction from its first test
  // inside the wall on, or where two successive tests lie in front of and behind its face. The
  // floor pixels 0.02 R–1.2 R from the wall against the closed form at N = 256, one test a
  // direction against 4 and 8 steps.
  const double R = 1.0, p = 0.5;
  std::string thin = kConcaveEdge;
  const std::string box = "size = [2.0, 6.0, 40.0]\n  translate = [-1.0, 3.0, 0.0]";
  thin.replace(thin.find(box), box.size(),
               "size = [0.03, 6.0, 40.0]\n  translate = [-0.015, 3.0, 0.0]");
  for (const char* method : {"uniform", "importance"}) {
    EdgeError e[3];
    const int steps[3] = {1, 4, 8};
    for (int i = 0; i < 3; ++i) {
      const Config config =
          withAo(thin, method, 256, true, {"ao.steps=" + std::to_string(steps[i])});
      const compositor::Image image = testing::renderConfig(config);
      e[i] = edgeError(config, image, "ao", [&](double s) { return edgeObscurance(s, R, p); });
      ASSERT_GT(e[i].pixels, 1000);
    }
    std::printf(
        "thin wall, %s (N = 256): mean |error| %.4f (bias %+.4f) one test a direction, %.4f "
        "(%+.4f) 4 steps, %.4f (%+.4f) 8 steps\n",
        method, e[0].meanAbs, e[0].bias, e[1].meanAbs, e[1].bias, e[2].meanAbs, e[2].bias);
    EXPECT_LT(e[1].meanAbs, 0.03) << method;
    EXPECT_LT(e[1].meanAbs, 0.5 * e[0].meanAbs) << method;
    EXPECT_LE(e[2].meanAbs, e[1].meanAbs + 0.002) << method;
  }
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

// The thesis's claims against the Embree ground truth of the same G-buffer. Each scene's
// reference is traced once (about 15 s at 800×450 on two cores) and shared by the tests.
const compositor::Image& sceneReference(const std::string& name, const Config& config) {
  static std::map<std::string, compositor::Image> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, reference(config)).first;
  return it->second;
}

Config sceneConfig(const std::string& toml, const std::string& file, const std::string& method,
                   int samples, bool raw, const std::string& transfer = "interreflection") {
  return parseConfig(toml, file,
                     {"ao.method=\"" + method + "\"", "ao.samples=" + std::to_string(samples),
                      raw ? "ao.interleave=1" : "ao.interleave=4", raw ? "ao.blur=0" : "ao.blur=2",
                      "ao.transfer=\"" + transfer + "\""});
}

double rmseAgainst(const compositor::Image& image, const compositor::Image& ref,
                   const char* channel, const char* refChannel) {
  return rmse({image, channel}, {ref, refChannel}, surfaceMask(image));
}

TEST(AmbientClaims, ImportanceSamplingBeatsUniformAtEqualSamples) {
  // Thesis 2.1: containment tests placed by importance (cosine directions, distances by μ') have
  // a lower error than uniformly placed, weighted ones at the same N — shown on the estimator
  // itself (no interleaving, no blur), against the cosine-weighted obscurance.
  const std::string text = defaultConfigText();
  const compositor::Image& ref =
      sceneReference("default", sceneConfig(text, kDefaultConfigName, "importance", 4, true));
  for (int n : {4, 8, 16}) {
    const double uniform = rmseAgainst(
        testing::renderConfig(sceneConfig(text, kDefaultConfigName, "uniform", n, true)), ref, "ao",
        "ao");
    const double importance = rmseAgainst(
        testing::renderConfig(sceneConfig(text, kDefaultConfigName, "importance", n, true)), ref,
        "ao", "ao");
    std::printf("default scene, N = %d: RMSE uniform %.4f, importance %.4f\n", n, uniform,
                importance);
    EXPECT_LT(importance, uniform) << "N = " << n;
  }
}

TEST(AmbientClaims, SlopeAwareVolumetricIntegrationBeatsTheClassic) {
  // Thesis 2.2: the integration over the tangent sphere (which follows the surface's slope) has a
  // lower error than the classic volumetric obscurance at the same N — against the volumetric
  // truth (the free fraction of the tangent sphere) and against the cosine-weighted obscurance.
  const std::string text = defaultConfigText();
  const compositor::Image& ref =
      sceneReference("default", sceneConfig(text, kDefaultConfigName, "importance", 4, true));
  for (int n : {4, 8, 16}) {
    const compositor::Image classic =
        testing::renderConfig(sceneConfig(text, kDefaultConfigName, "vao", n, true));
    const compositor::Image slope =
        testing::renderConfig(sceneConfig(text, kDefaultConfigName, "vao-slope", n, true));
    for (const char* truth : {"volume", "ao"}) {
      const double a = rmseAgainst(classic, ref, "ao", truth),
                   b = rmseAgainst(slope, ref, "ao", truth);
      std::printf("default scene, N = %d: RMSE against %s: vao %.4f, vao-slope %.4f\n", n, truth, a,
                  b);
      EXPECT_LT(b, a) << "N = " << n << " against " << truth;
    }
  }
}

TEST(AmbientClaims, InterreflectionTransferBeatsObscuranceAtHighAlbedo) {
  // Thesis 2.3: with albedo 0.8 everywhere (configs/room.toml), W = O / (1 − a(1 − O)) is closer
  // to the interreflection walk than O itself, on the same obscurance.
  const std::string file = std::string(CLUSTERLIGHT_SOURCE_DIR) + "/configs/room.toml";
  const std::string text = readConfigFile(file);
  const compositor::Image& ref =
      sceneReference("room", sceneConfig(text, file, "importance", 16, false));
  double error[2];
  for (int i = 0; i < 2; ++i) {
    const compositor::Image image = testing::renderConfig(sceneConfig(
        text, file, "importance", 16, false, i == 0 ? "obscurance" : "interreflection"));
    error[i] = rmseAgainst(image, ref, "transfer.G", "transfer.G");
  }
  std::printf("room (albedo 0.8): RMSE of the transfer: obscurance %.4f, interreflection %.4f\n",
              error[0], error[1]);
  EXPECT_LT(error[1], error[0]);
}

}  // namespace
}  // namespace cl
