// Randomized invariance of the two decompositions, end to end: cases drawn from a seed printed at
// the start — the scene (the default, a VDB, procedural boxes with surfaces inside the volume),
// the camera (inside or outside the volume's box, on a split plane of the kd-tree or off it, along
// an axis or not), an odd image size, 2–9 ranks, the volume's seed, samples per pixel (1 to 1024),
// bounces, the sampler and the transmittance estimators — each rendered by the executable in tile
// mode on one rank and in brick mode on the case's ranks. Each case must:
//  - exit 0 both ways (no CHECK, no internal error);
//  - give the same surfaces bit for bit (every channel but the colour, which the volume tints, and
//    the volume's own), but where coincident surfaces tie in depth (counted, printed);
//  - give the same volume: over the cloud's pixels and over each quarter of them, the mean of
//    brick − tile of volume.R, G, B and T within 4 standard errors (the pixels' estimates are
//    independent: the error of a region's mean is the spread of its differences over √n); a
//    region past 4 is rendered again with four more seeds a side, and the case fails if the mean
//    of the five is past 4 as well (a bias stays, a fluctuation does not);
//  - end every forwarded path exactly once (launched = ended by kind over the ranks, none lost).
// A failure prints the command lines that reproduce it.
//
//   stress --exe build/clusterlight [--mpirun mpirun] [--seed S] [--cases N | --minutes M]
//          [--work DIR] [--samples-pixels P] [--case K]
//   stress --exe build/clusterlight --ranks N [--config FILE] --set KEY=VALUE...
//
// The second form checks one case given by hand (the embedded default scene, or FILE, with the
// overrides) the same way, on N ranks in brick mode.
// --samples-pixels: the most pixel samples a case renders (image area × samples; larger images
// take fewer samples); --case K: only case K of the seed's sequence (reproduction).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "node/config/config.hpp"
#include "node/frame/bricks.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string exe = "build/clusterlight", mpirun = "mpirun", work;
  std::uint64_t seed = 0;
  bool seeded = false;
  int cases = 12, onlyCase = -1;
  double minutes = 0.0;
  double samplesPixels = 1.5e6;
  // A case given by hand: its ranks (0: none given), config file and overrides.
  int givenRanks = 0;
  std::string givenConfig;
  std::vector<std::string> givenSets;
};

// One drawn case: the config file (empty: the embedded default), the --set overrides, the rank
// count, and a description.
struct Case {
  int index = 0;
  std::string config;
  std::vector<std::string> sets;
  int ranks = 2;
  std::string what;
  int seed = -1;  // brick mode's volume.seed (tile mode's 1000 more); -1: from the index
};

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string vec(double x, double y, double z) {
  return "[" + num(x) + "," + num(y) + "," + num(z) + "]";
}

// A render of `c` in `mode` on `ranks` ranks into `stem`.exr and `stem`.json: the command line.
std::string command(const Options& o, const Case& c, const std::string& mode, int ranks, int seed,
                    const std::string& stem) {
  std::string cmd = "LP_NUM_THREADS=1 " + o.mpirun + " -n " + std::to_string(ranks) + " " +
                    quoted(o.exe) + " render";
  if (!c.config.empty()) cmd += " " + quoted(c.config);
  cmd +=
      " -q --mode " + mode + " -o " + quoted(stem + ".exr") + " --stats " + quoted(stem + ".json");
  for (const std::string& s : c.sets) cmd += " --set " + quoted(s);
  cmd += " --set volume.seed=" + std::to_string(seed);
  return cmd;
}

struct Render {
  int status = 0;
  std::string cmd, log;
  std::map<std::string, std::vector<float>> channels;
  int width = 0, height = 0;
  nlohmann::json stats;
};

std::string tail(const std::string& file, std::size_t chars) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  const std::string t = s.str();
  return t.size() > chars ? t.substr(t.size() - chars) : t;
}

Render run(const Options& o, const Case& c, const std::string& mode, int ranks, int seed,
           const std::string& stem) {
  Render r;
  r.cmd = command(o, c, mode, ranks, seed, stem);
  const std::string log = stem + ".log";
  r.status = std::system((r.cmd + " >" + quoted(log) + " 2>&1").c_str());
  r.log = tail(log, 2000);
  if (r.status != 0) return r;
  auto in = OIIO::ImageInput::open(stem + ".exr");
  if (!in) {
    r.status = -1;
    r.log += "\ncannot read " + stem + ".exr";
    return r;
  }
  const OIIO::ImageSpec& spec = in->spec();
  r.width = spec.width;
  r.height = spec.height;
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
  for (int ch = 0; ch < spec.nchannels; ++ch) {
    std::vector<float>& plane = r.channels[spec.channelnames[ch]];
    plane.resize(static_cast<std::size_t>(spec.width) * spec.height);
    for (std::size_t i = 0; i < plane.size(); ++i) plane[i] = pixels[i * spec.nchannels + ch];
  }
  std::ifstream js(stem + ".json");
  r.stats = nlohmann::json::parse(js);
  return r;
}

// --- drawing a case ----------------------------------------------------------------------------

struct Box {
  double lo[3], hi[3];
};

// A procedural scene of boxes, some of them inside the volume's box, under a procedural medium.
std::string boxesConfig(std::mt19937_64& rng, const Box& v, const std::string& type) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream t;
  t << "[camera]\nposition = [0.0, 2.0, 10.0]\nlook_at = [0.0, 1.0, 0.0]\n\n";
  t << "[sun]\ndirection = " << vec(u(rng) - 0.5, 0.3 + u(rng), u(rng) - 0.5)
    << "\ncolor = [3.0, 2.9, 2.7]\n\n";
  t << "[volume]\ntype = \"" << type << "\"\nmin = " << vec(v.lo[0], v.lo[1], v.lo[2])
    << "\nmax = " << vec(v.hi[0], v.hi[1], v.hi[2]) << "\nvoxel_size = " << num(0.05 + 0.1 * u(rng))
    << "\ndensity = " << num(0.2 + 3.0 * u(rng)) << "\nalbedo = " << num(0.3 + 0.7 * u(rng))
    << "\ng = " << num(1.6 * u(rng) - 0.8) << "\n\n";
  t << "[[object]]\ntype = \"plane\"\nwidth = 30.0\ndepth = 30.0\n\n";
  const int boxes = 2 + static_cast<int>(u(rng) * 6);
  for (int i = 0; i < boxes; ++i) {
    const bool inside = i % 2 == 0;  // every other box stands in the medium
    double c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = inside ? v.lo[a] + (0.2 + 0.6 * u(rng)) * (v.hi[a] - v.lo[a]) : 10.0 * u(rng) - 5.0;
    if (!inside) c[1] = 0.5;
    t << "[[object]]\ntype = \"box\"\nsize = "
      << vec(0.2 + 1.5 * u(rng), 0.2 + 1.5 * u(rng), 0.2 + 1.5 * u(rng))
      << "\ntranslate = " << vec(c[0], c[1], c[2]) << "\nrotate = " << vec(0.0, 360.0 * u(rng), 0.0)
      << "\nalbedo = " << vec(0.2 + 0.7 * u(rng), 0.2 + 0.7 * u(rng), 0.2 + 0.7 * u(rng)) << "\n\n";
  }
  return t.str();
}

Case drawCase(std::mt19937_64& rng, const Options& o, int index, const fs::path& dir) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](int n) { return static_cast<int>(u(rng) * n) % n; };
  Case c;
  c.index = index;
  c.ranks = 2 + pick(8);
  // The scene and the volume's box.
  const int scene = pick(3);
  Box v{{-1.5, 3.4, -5.0}, {5.5, 6.2, 0.5}};  // the default scene's cloud
  const char* kinds[] = {"box", "ramp", "shell", "cloud"};
  std::ostringstream what;
  if (scene == 1) {
    // The default scene's objects with a VDB of a procedural medium (its own box).
    const cl::ProceduralVolume pv[] = {cl::ProceduralVolume::kCloud,
                                       cl::ProceduralVolume::kThinShell,
                                       cl::ProceduralVolume::kLinearRamp};
    const int k = pick(3);
    for (int a = 0; a < 3; ++a) {
      const double mid = 0.5 * (v.lo[a] + v.hi[a]), half = 0.5 * (v.hi[a] - v.lo[a]);
      const double s = 0.6 + 0.6 * u(rng);
      v.lo[a] = mid - s * half;
      v.hi[a] = mid + s * half;
    }
    const std::string vdb = (dir / ("case" + std::to_string(index) + ".vdb")).string();
    cl::writeProceduralVdb(
        pv[k],
        cl::Bounds{glm::vec3(v.lo[0], v.lo[1], v.lo[2]), glm::vec3(v.hi[0], v.hi[1], v.hi[2])},
        0.08f, static_cast<float>(1.0 + 5.0 * u(rng)), vdb, "density");
    c.sets.push_back("volume.type=\"file\"");
    c.sets.push_back("volume.file=\"" + vdb + "\"");
    what << "default objects, VDB " << (k == 0 ? "cloud" : k == 1 ? "shell" : "ramp");
  } else if (scene == 2) {
    for (int a = 0; a < 3; ++a) {
      v.lo[a] = a == 1 ? 0.2 * u(rng) : -3.0 + 2.0 * u(rng);  // above the floor
      v.hi[a] = v.lo[a] + 2.0 + 4.0 * u(rng);
    }
    const std::string type = kinds[pick(4)];
    c.config = (dir / ("case" + std::to_string(index) + ".toml")).string();
    std::ofstream(c.config) << boxesConfig(rng, v, type);
    what << "boxes in a " << type;
  } else {
    what << "default scene";
  }
  // The camera: inside the volume's box or outside it, on a split plane of the bricks or not,
  // along an axis or not.
  const bool inside = u(rng) < 0.4, onSplit = u(rng) < 0.5, axis = u(rng) < 0.35;
  double p[3], look[3], up[3] = {0.0, 1.0, 0.0};
  double mid[3], diag = 0.0;
  for (int a = 0; a < 3; ++a) {
    mid[a] = 0.5 * (v.lo[a] + v.hi[a]);
    diag += (v.hi[a] - v.lo[a]) * (v.hi[a] - v.lo[a]);
  }
  diag = std::sqrt(diag);
  const int axisOf = pick(3);
  const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
  if (inside) {
    for (int a = 0; a < 3; ++a) p[a] = v.lo[a] + (0.1 + 0.8 * u(rng)) * (v.hi[a] - v.lo[a]);
  } else if (axis) {
    // Outside, on a line along the axis through the box.
    for (int a = 0; a < 3; ++a) p[a] = v.lo[a] + (0.1 + 0.8 * u(rng)) * (v.hi[a] - v.lo[a]);
    p[axisOf] = mid[axisOf] - sign * (0.6 + u(rng)) * diag;
  } else {
    const double theta = 2.0 * M_PI * u(rng), z = 1.6 * u(rng) - 0.6, r = std::sqrt(1.0 - z * z);
    const double dist = (0.8 + 1.5 * u(rng)) * diag;
    p[0] = mid[0] + dist * r * std::cos(theta);
    p[1] = std::max(0.3, mid[1] + dist * z);
    p[2] = mid[2] + dist * r * std::sin(theta);
  }
  std::string split;
  if (onSplit) {
    // A split plane of the tree the render will build (the same inputs: the config, the ranks).
    std::vector<std::string> sets = c.sets;
    sets.push_back("render.mode=\"bricks\"");
    std::string text = cl::defaultConfigText(), name = cl::kDefaultConfigName;
    if (!c.config.empty()) {
      std::ifstream in(c.config);
      std::stringstream s;
      s << in.rdbuf();
      text = s.str();
      name = c.config;
    }
    const cl::Config config = cl::parseConfig(text, name, sets);
    cl::Scene s = cl::buildScene(config);
    const cl::VolumeExtent extent = cl::volumeExtent(config.volume);
    s.bounds.extend(extent.bounds);
    const cl::decomp::KdTree tree =
        cl::brickTree(s, c.ranks, &extent.bounds, config.render.brickBalance);
    std::vector<cl::decomp::KdTree::Node> inner;
    for (const cl::decomp::KdTree::Node& n : tree.nodes())
      if (n.axis >= 0) inner.push_back(n);
    if (!inner.empty()) {
      const cl::decomp::KdTree::Node& n = inner[static_cast<std::size_t>(pick(inner.size()))];
      p[n.axis] = n.split;
      split = std::string(" on the split ") + "xyz"[n.axis] + " = " + num(n.split);
    }
  }
  if (axis) {
    const int a = axisOf;
    for (int b = 0; b < 3; ++b) look[b] = p[b];
    look[a] += sign * diag;
    if (a == 1) up[1] = 0.0, up[2] = 1.0;
    what << ", camera " << (inside ? "inside" : "outside") << split << ", looking along "
         << (sign > 0 ? "+" : "-") << "xyz"[a];
  } else {
    for (int b = 0; b < 3; ++b) look[b] = mid[b] + 0.3 * (u(rng) - 0.5) * (v.hi[b] - v.lo[b]);
    if (inside) look[1] = p[1] + 0.5 * (u(rng) - 0.5) * diag, look[0] += 0.5 * diag;
    what << ", camera " << (inside ? "inside" : "outside") << split;
  }
  c.sets.push_back("camera.position=" + vec(p[0], p[1], p[2]));
  c.sets.push_back("camera.look_at=" + vec(look[0], look[1], look[2]));
  c.sets.push_back("camera.up=" + vec(up[0], up[1], up[2]));
  // The image (odd sizes), the samples (log-uniform in 1–1024) and the work bound.
  int samples = std::clamp(static_cast<int>(std::exp2(10.0 * u(rng)) + 0.5), 1, 1024);
  const int bounces = std::clamp(static_cast<int>(std::exp2(10.0 * u(rng) * u(rng))), 1, 1024);
  if (bounces > 64) samples = std::min(samples, 64);
  int w = 17 + 2 * pick(56), h = 17 + 2 * pick(40);
  while (static_cast<double>(w) * h * samples > o.samplesPixels && (w > 17 || h > 17)) {
    w = std::max(17, ((w * 3 / 4) | 1));
    h = std::max(17, ((h * 3 / 4) | 1));
  }
  c.sets.push_back("image.width=" + std::to_string(w));
  c.sets.push_back("image.height=" + std::to_string(h));
  c.sets.push_back("volume.samples=" + std::to_string(samples));
  c.sets.push_back("volume.bounces=" + std::to_string(bounces));
  const char* samplers[] = {"majorant-grid", "woodcock"};
  const char* estimators[] = {"ratio", "residual", "unbiased-raymarch", "track-length"};
  const int every[] = {0, 1, 3, 16};
  const std::string sampler = samplers[pick(2)], camera = estimators[pick(4)],
                    shadow = estimators[pick(4)];
  const int e = every[pick(4)];
  c.sets.push_back("volume.sampler=\"" + sampler + "\"");
  c.sets.push_back("volume.transmittance=\"" + camera + "\"");
  c.sets.push_back("volume.shadow_transmittance=\"" + shadow + "\"");
  c.sets.push_back("volume.transmittance_every=" + std::to_string(e));
  c.sets.push_back("sun.shadow_map_size=512");
  c.sets.push_back("bloom.enabled=false");
  if (u(rng) < 0.5) c.sets.push_back("fog.enabled=false");
  if (u(rng) < 0.3) c.sets.push_back("ao.method=\"off\"");
  what << "; " << w << "×" << h << ", " << samples << " spp, " << bounces << " bounces, " << sampler
       << ", T " << camera << " every " << e << ", shadows " << shadow << "; " << c.ranks
       << " ranks";
  c.what = what.str();
  return c;
}

// --- checking a case ---------------------------------------------------------------------------

const char* const kVolumeChannels[] = {"volume.R", "volume.G", "volume.B", "volume.T"};

bool isVolumeChannel(const std::string& name) {
  return name.rfind("volume.", 0) == 0 || name == "R" || name == "G" || name == "B" || name == "A";
}

// The regions: the cloud's pixels (where either render's T is below 1), then each quarter of
// their bounding box.
std::vector<std::vector<std::size_t>> regions(const Render& a, const Render& b) {
  const std::vector<float>& ta = a.channels.at("volume.T");
  const std::vector<float>& tb = b.channels.at("volume.T");
  std::vector<std::size_t> cloud;
  int x0 = a.width, x1 = -1, y0 = a.height, y1 = -1;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * a.width + x;
      if (ta[i] < 1.0f - 1e-6f || tb[i] < 1.0f - 1e-6f) {
        cloud.push_back(i);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  std::vector<std::vector<std::size_t>> out{cloud};
  const int mx = (x0 + x1) / 2, my = (y0 + y1) / 2;
  for (int q = 0; q < 4; ++q) {
    std::vector<std::size_t> part;
    for (std::size_t i : cloud) {
      const int x = static_cast<int>(i % a.width), y = static_cast<int>(i / a.width);
      if ((x > mx) == ((q & 1) != 0) && (y > my) == ((q & 2) != 0)) part.push_back(i);
    }
    out.push_back(part);
  }
  return out;
}

// z of the mean difference over a region's pixels, of the mean images of `tiles` and `bricks`.
double zScore(const std::vector<const Render*>& tiles, const std::vector<const Render*>& bricks,
              const std::string& channel, const std::vector<std::size_t>& region, double& diff,
              double& se) {
  std::vector<double> d;
  for (std::size_t i : region) {
    double t = 0.0, b = 0.0;
    for (const Render* r : tiles) t += r->channels.at(channel)[i];
    for (const Render* r : bricks) b += r->channels.at(channel)[i];
    d.push_back(b / static_cast<double>(bricks.size()) - t / static_cast<double>(tiles.size()));
  }
  double mean = 0.0, sq = 0.0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  for (double x : d) sq += (x - mean) * (x - mean);
  diff = mean;
  se = std::sqrt(sq / static_cast<double>(d.size() - 1) / static_cast<double>(d.size()));
  // Differences at the floats' rounding (a region the medium barely touches) are not a bias.
  return std::abs(mean) <= 1e-6 ? 0.0 : mean / std::max(se, 1e-300);
}

constexpr double kZ = 4.0;
constexpr std::size_t kRegionPixels = 24;  // a region smaller than this is not tested

struct Outcome {
  bool ok = true;
  std::vector<std::string> problems;
  double worstZ = 0.0;
  std::size_t cloudPixels = 0;  // pixels the medium covers
  std::size_t depthTies = 0;    // pixels of coincident surfaces (checkSurfaces)
};

void fail(Outcome& out, const std::string& what) {
  out.ok = false;
  out.problems.push_back(what);
}

// Launched = ended for every kind of path over the brick render's ranks, none lost.
void checkPaths(const Render& brick, Outcome& out) {
  const char* kinds[] = {"path", "transmittance", "shadow"};
  for (const char* k : kinds) {
    std::uint64_t launched = 0, ended = 0;
    for (const auto& r : brick.stats["per_rank"]) {
      launched += r["forwarding"]["launched"][k].get<std::uint64_t>();
      ended += r["forwarding"]["ended_here"][k].get<std::uint64_t>();
    }
    if (launched != ended)
      fail(out, std::string(k) + ": " + std::to_string(launched) + " launched, " +
                    std::to_string(ended) + " ended");
  }
  for (const auto& r : brick.stats["per_rank"])
    if (r["forwarding"]["lost"].get<std::uint64_t>() != 0)
      fail(out, "rank " + std::to_string(r["rank"].get<int>()) + " lost paths");
}

// Every surface channel bit for bit, except where two surfaces tie in depth: a pixel whose Z is
// the same float in both renders but whose other channels differ shows coincident faces of
// different objects (z-fighting), which the draw order resolves on one rank and the depth
// composite by its rank order in brick mode. Those are counted, not failed.
void checkSurfaces(const Render& tile, const Render& brick, Outcome& out) {
  std::vector<const std::vector<float>*> a, b;
  std::vector<std::string> names;
  for (const auto& [name, plane] : tile.channels) {
    if (isVolumeChannel(name)) continue;
    const auto other = brick.channels.find(name);
    if (other == brick.channels.end()) {
      fail(out, "channel " + name + " missing in brick mode");
      return;
    }
    names.push_back(name);
    a.push_back(&plane);
    b.push_back(&other->second);
  }
  const std::vector<float>& za = tile.channels.at("Z");
  const std::vector<float>& zb = brick.channels.at("Z");
  std::size_t differ = 0;
  for (std::size_t i = 0; i < za.size(); ++i) {
    std::string first;
    for (std::size_t c = 0; c < names.size() && first.empty(); ++c)
      if (std::memcmp(&(*a[c])[i], &(*b[c])[i], sizeof(float)) != 0) first = names[c];
    if (first.empty()) continue;
    if (std::memcmp(&za[i], &zb[i], sizeof(float)) == 0 && std::isfinite(za[i])) {
      ++out.depthTies;
      continue;
    }
    if (differ++ < 3)
      fail(out, first + " differs at (" + std::to_string(i % tile.width) + ", " +
                    std::to_string(i / tile.width) + ")");
  }
  if (differ > 3) fail(out, std::to_string(differ) + " pixels differ in all");
}

Outcome checkCase(const Options& o, const Case& c, const fs::path& dir) {
  Outcome out;
  out.cloudPixels = 0;
  const std::string stem = (dir / ("case" + std::to_string(c.index))).string();
  const int seed = c.seed >= 0 ? c.seed : 2000 + c.index;
  const Render tile = run(o, c, "tiles", 1, seed + 1000, stem + ".tile");
  const Render brick = run(o, c, "bricks", c.ranks, seed, stem + ".brick");
  for (const Render* r : {&tile, &brick})
    if (r->status != 0) {
      fail(out, "exit status " + std::to_string(r->status) + ":\n" + r->log);
      return out;
    }
  checkPaths(brick, out);
  checkSurfaces(tile, brick, out);
  const std::vector<std::vector<std::size_t>> parts = regions(tile, brick);
  out.cloudPixels = parts[0].size();
  const char* names[] = {"cloud", "quarter 1", "quarter 2", "quarter 3", "quarter 4"};
  // Confirmation renders, made at most once a case.
  std::vector<Render> moreTiles, moreBricks;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].size() < kRegionPixels) continue;
    for (const char* channel : kVolumeChannels) {
      double diff = 0.0, se = 0.0;
      const double z = zScore({&tile}, {&brick}, channel, parts[p], diff, se);
      out.worstZ = std::max(out.worstZ, std::abs(z));
      if (std::abs(z) <= kZ) continue;
      if (moreTiles.empty())
        for (int k = 1; k <= 4; ++k) {
          moreTiles.push_back(
              run(o, c, "tiles", 1, seed + 1000 + 100000 * k, stem + ".tile" + std::to_string(k)));
          moreBricks.push_back(
              run(o, c, "bricks", c.ranks, seed + 100000 * k, stem + ".brick" + std::to_string(k)));
          if (moreTiles.back().status != 0 || moreBricks.back().status != 0) {
            fail(out,
                 "a confirmation render failed:\n" + moreTiles.back().log + moreBricks.back().log);
            return out;
          }
        }
      std::vector<const Render*> tiles{&tile}, bricks{&brick};
      for (const Render& r : moreTiles) tiles.push_back(&r);
      for (const Render& r : moreBricks) bricks.push_back(&r);
      double diff5 = 0.0, se5 = 0.0;
      const double z5 = zScore(tiles, bricks, channel, parts[p], diff5, se5);
      std::printf(
          "    %s, %s: brick − tile %+.3g ± %.3g (%.2f SE) over %zu pixels; five seeds "
          "a side: %+.3g ± %.3g (%.2f SE)\n",
          names[p], channel, diff, se, z, parts[p].size(), diff5, se5, z5);
      if (std::abs(z5) > kZ)
        fail(out, std::string(names[p]) + ", " + channel + ": brick − tile " + num(diff5) + " ± " +
                      num(se5) + " (" + num(z5) + " SE) over five seeds a side");
    }
  }
  if (!out.ok) {
    out.problems.push_back("reproduce:\n  " + tile.cmd + "\n  " + brick.cmd);
  }
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "stress: %s wants a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--exe") {
      o.exe = fs::absolute(value()).string();
    } else if (a == "--mpirun") {
      o.mpirun = value();
    } else if (a == "--seed") {
      o.seed = std::stoull(value());
      o.seeded = true;
    } else if (a == "--cases") {
      o.cases = std::stoi(value());
    } else if (a == "--case") {
      o.onlyCase = std::stoi(value());
    } else if (a == "--minutes") {
      o.minutes = std::stod(value());
    } else if (a == "--work") {
      o.work = value();
    } else if (a == "--samples-pixels") {
      o.samplesPixels = std::stod(value());
    } else if (a == "--ranks") {
      o.givenRanks = std::stoi(value());
    } else if (a == "--config") {
      o.givenConfig = fs::absolute(value()).string();
    } else if (a == "--set") {
      o.givenSets.push_back(value());
    } else {
      std::fprintf(stderr, "stress: unknown argument %s (see tests/stress/stress.cpp)\n",
                   a.c_str());
      std::exit(2);
    }
  }
  if (!o.seeded) {
    o.seed = static_cast<std::uint64_t>(
        std::chrono::system_clock::now().time_since_epoch().count() % 1000000007);
    if (const char* s = std::getenv("CLUSTERLIGHT_STRESS_SEED")) o.seed = std::stoull(s);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse(argc, argv);
  const fs::path dir =
      o.work.empty() ? fs::temp_directory_path() / ("clusterlight-stress-" + std::to_string(o.seed))
                     : fs::path(o.work);
  fs::create_directories(dir);
  if (o.givenRanks > 0) {
    Case c;
    c.config = o.givenConfig;
    for (const std::string& set : o.givenSets)
      if (set.rfind("volume.seed=", 0) == 0)
        c.seed = std::stoi(set.substr(12));
      else
        c.sets.push_back(set);
    c.ranks = o.givenRanks;
    std::printf("given case, %d ranks:", c.ranks);
    for (const std::string& set : c.sets) std::printf(" %s", set.c_str());
    std::printf("\n");
    const Outcome out = checkCase(o, c, dir);
    std::printf(out.ok ? "  ok: the medium on %zu pixels, largest |z| %.2f\n" : "  FAILED:\n",
                out.cloudPixels, out.worstZ);
    for (const std::string& p : out.problems) std::printf("  - %s\n", p.c_str());
    return out.ok ? 0 : 1;
  }
  std::printf("stress: seed %llu (%s), %s; work in %s\n", static_cast<unsigned long long>(o.seed),
              o.seeded ? "given" : "drawn",
              o.minutes > 0 ? (num(o.minutes) + " minutes").c_str()
                            : (std::to_string(o.cases) + " cases").c_str(),
              dir.c_str());
  std::fflush(stdout);
  std::mt19937_64 rng(o.seed);
  const auto start = std::chrono::steady_clock::now();
  auto elapsedMinutes = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;
  };
  int done = 0, failed = 0;
  for (int index = 0;; ++index) {
    if (o.onlyCase >= 0 ? index > o.onlyCase
                        : (o.minutes > 0 ? elapsedMinutes() >= o.minutes : index >= o.cases))
      break;
    // Each case draws from a stream of its own, so case K is the same whatever ran before it.
    std::mt19937_64 caseRng(rng() ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(index)));
    if (o.onlyCase >= 0 && index != o.onlyCase) continue;
    const Case c = drawCase(caseRng, o, index, dir);
    const auto caseStart = std::chrono::steady_clock::now();
    std::printf("case %d: %s\n", index, c.what.c_str());
    std::fflush(stdout);
    const Outcome out = checkCase(o, c, dir);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
    ++done;
    if (out.ok) {
      std::printf("  ok: the medium on %zu pixels, largest |z| %.2f, %.1f s%s\n", out.cloudPixels,
                  out.worstZ, seconds,
                  out.depthTies ? (", " + std::to_string(out.depthTies) +
                                   " pixels of coincident surfaces tied in depth")
                                      .c_str()
                                : "");
    } else {
      ++failed;
      std::printf("  FAILED (%.1f s; seed %llu, case %d: stress --seed %llu --case %d):\n", seconds,
                  static_cast<unsigned long long>(o.seed), index,
                  static_cast<unsigned long long>(o.seed), index);
      for (const std::string& p : out.problems) std::printf("  - %s\n", p.c_str());
    }
    std::fflush(stdout);
  }
  std::printf("stress: seed %llu, %d cases, %d failed, %.1f minutes\n",
              static_cast<unsigned long long>(o.seed), done, failed, elapsedMinutes());
  if (failed == 0 && o.work.empty()) fs::remove_all(dir);
  return failed == 0 ? 0 : 1;
}
