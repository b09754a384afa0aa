#include "node/reference/ao_reference.hpp"

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "core/check.hpp"
#include "node/scene/camera.hpp"

namespace cl {

namespace {

constexpr float kPi = 3.14159265358979f;

// PCG32 (O'Neill 2014): small, fast, and seeded per pixel so the result does not depend on how
// pixels are split among threads or ranks.
class Pcg {
 public:
  Pcg(std::uint64_t seed, std::uint64_t stream) : inc_((stream << 1u) | 1u) {
    next();
    state_ += seed;
    next();
  }
  std::uint32_t next() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  float uniform() { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); }

 private:
  std::uint64_t state_ = 0, inc_;
};

// The direction about unit n with cos θ = c and azimuth 2π·u2.
glm::vec3 directionAbout(const glm::vec3& n, float c, float u2) {
  const float r = std::sqrt(std::max(0.0f, 1.0f - c * c)), phi = 2.0f * kPi * u2;
  const float s = n.z >= 0.0f ? 1.0f : -1.0f;
  const float a = -1.0f / (s + n.z), b = n.x * n.y * a;
  const glm::vec3 t(1.0f + s * n.x * n.x * a, s * b, -s * n.x), bt(b, s + n.y * n.y * a, -n.y);
  return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * bt + c * n);
}

// Cosine-distributed (pdf cos θ/π): cos θ = √(1 − u1).
glm::vec3 cosineDirection(const glm::vec3& n, float u1, float u2) {
  return directionAbout(n, std::sqrt(std::max(0.0f, 1.0f - u1)), u2);
}

glm::vec3 cosineDirection(const glm::vec3& n, Pcg& rng) {
  const float u1 = rng.uniform();
  return cosineDirection(n, u1, rng.uniform());
}

// Batch means: each batch of stratified rays is one independent estimate, so the spread of the
// batch means measures the error of their mean (per-ray variance would ignore the strata).
struct Running {
  double sum = 0.0, squares = 0.0;
  int n = 0;
  void add(double v) { sum += v, squares += v * v, ++n; }
  [[nodiscard]] double mean() const { return n > 0 ? sum / n : 0.0; }
  // 95 % half-width of the mean: Student's t for n − 1 degrees of freedom, approximated by
  // 1.96 + 2.4/(n − 1) (within 3 % from 7 degrees of freedom on).
  [[nodiscard]] double halfWidth() const {
    if (n < 2) return 1e30;
    const double m = sum / n, var = std::max(0.0, (squares - n * m * m) / (n - 1));
    return (1.96 + 2.4 / (n - 1)) * std::sqrt(var / n);
  }
};

constexpr int kStrata = 8;  // a batch: 8 × 8 jittered strata of (u1, u2)
constexpr int kBatch = kStrata * kStrata;

}  // namespace

const std::vector<std::string>& aoReferenceChannels() {
  static const std::vector<std::string> kChannels = {"ao",           "ao.error",       "volume",
                                                     "volume.error", "transfer.R",     "transfer.G",
                                                     "transfer.B",   "transfer.error", "rays"};
  return kChannels;
}

compositor::Image referenceAo(const Config& config, const EmbreeScene& scene,
                              const compositor::Fragment& gbuffer, const Region& region,
                              const AoReferenceSettings& settings) {
  const int W = config.image.width, H = config.image.height;
  CL_CHECK_EQ(gbuffer.width(), W);
  CL_CHECK_EQ(gbuffer.height(), H);
  const CameraMatrices cam = cameraMatrices(config.camera, W, H);
  const float R = config.ao.radius, p = config.ao.falloffExponent;
  auto mu = [&](float d) { return d >= R ? 1.0f : std::pow(std::max(d, 0.0f) / R, p); };
  compositor::Image out(region.width, region.height, aoReferenceChannels());
  const int channels = out.channelCount();

  auto pixel = [&](int px, int py, float* o) {
    const auto* g = reinterpret_cast<const float*>(gbuffer.pixel(px, py));
    const float depth = g[0];
    if (!std::isfinite(depth)) {
      const float open[] = {1, 0, 1, 0, 1, 1, 1, 0, 0};
      std::copy(open, open + 9, o);
      return;
    }
    // The same point as the screen-space pass: pixel centre at view depth d (GL rows bottom-up).
    const float ndcX = (static_cast<float>(px) + 0.5f) / static_cast<float>(W) * 2.0f - 1.0f;
    const float ndcY =
        (static_cast<float>(H - 1 - py) + 0.5f) / static_cast<float>(H) * 2.0f - 1.0f;
    const glm::vec3 view(ndcX * cam.tanHalfFovY * cam.aspect * depth,
                         ndcY * cam.tanHalfFovY * depth, -depth);
    const glm::vec3 x = glm::vec3(cam.inverseView * glm::vec4(view, 1.0f));
    const glm::vec3 n = glm::normalize(glm::vec3(g[1], g[2], g[3]));
    const float eps = 1e-4f * (1.0f + depth);
    Pcg rng(static_cast<std::uint64_t>(py) * W + px, settings.seed);
    Running ao, volume, transfer[3];
    int rays = 0;
    auto worstTransfer = [&] {
      return std::max({transfer[0].halfWidth(), transfer[1].halfWidth(), transfer[2].halfWidth()});
    };
    while (rays < settings.maxRays) {
      double batchAo = 0.0, batchVolume = 0.0;
      glm::dvec3 batchTransfer(0.0);
      for (int b = 0; b < kBatch; ++b) {
        const float u1 = (static_cast<float>(b % kStrata) + rng.uniform()) / kStrata;
        const float u2 = (static_cast<float>(b / kStrata) + rng.uniform()) / kStrata;
        // Obscurance: cosine-distributed rays, μ of the first occluder's distance.
        const glm::vec3 w = cosineDirection(n, u1, u2);
        const RayHit first = scene.trace(x + eps * n, w, 0.0f, R);
        batchAo += first.hit ? mu(first.distance) : 1.0f;
        // Tangent sphere: the chord from x along w is 2R cos θ long. Directions drawn with pdf
        // 2cos³θ/π make the estimate the cube of the chord's free fraction (1 where open).
        const float c3 = std::pow(std::max(1.0f - u1, 1e-12f), 0.25f);
        const glm::vec3 w3 = directionAbout(n, c3, u2);
        const float chord = 2.0f * R * c3;
        const RayHit seen = scene.trace(x + eps * n, w3, 0.0f, chord);
        const float free = seen.hit ? seen.distance / chord : 1.0f;
        batchVolume += free * free * free;
        // Interreflection walk, starting with the obscurance ray.
        glm::vec3 value(0.0f), weight(1.0f);
        RayHit hit = first;
        glm::vec3 from = x;
        glm::vec3 dir = w;
        for (int bounce = 0; bounce < 256; ++bounce) {
          if (!hit.hit || hit.distance >= R) {
            value += weight;
            break;
          }
          const float m = mu(hit.distance);
          value += weight * m;
          weight *= (1.0f - m) * hit.albedo;
          const float strongest = std::max({weight.x, weight.y, weight.z});
          if (strongest <= 0.0f) break;
          if (strongest < 0.25f) {  // Russian roulette
            const float survive = strongest / 0.25f;
            if (rng.uniform() >= survive) break;
            weight /= survive;
          }
          from += dir * hit.distance;
          const glm::vec3 normal = hit.normal;
          dir = cosineDirection(normal, rng);
          const float off = 1e-4f * (1.0f + glm::length(from - x));
          hit = scene.trace(from + off * normal, dir, 0.0f, R);
        }
        batchTransfer += glm::dvec3(value);
      }
      rays += kBatch;
      ao.add(batchAo / kBatch);
      volume.add(batchVolume / kBatch);
      for (int c = 0; c < 3; ++c) transfer[c].add(batchTransfer[c] / kBatch);
      if (rays < settings.minRays) continue;
      if (ao.halfWidth() <= settings.targetError && volume.halfWidth() <= settings.targetError &&
          worstTransfer() <= settings.targetError)
        break;
    }
    const float values[] = {static_cast<float>(ao.mean()),
                            static_cast<float>(ao.halfWidth()),
                            static_cast<float>(volume.mean()),
                            static_cast<float>(volume.halfWidth()),
                            static_cast<float>(transfer[0].mean()),
                            static_cast<float>(transfer[1].mean()),
                            static_cast<float>(transfer[2].mean()),
                            static_cast<float>(worstTransfer()),
                            static_cast<float>(rays)};
    std::copy(values, values + 9, o);
  };

  std::atomic<int> nextRow{0};
  auto worker = [&] {
    for (int y; (y = nextRow.fetch_add(1)) < region.height;) {
      float* row = out.row(y).data();
      for (int x = 0; x < region.width; ++x) pixel(region.x + x, region.y + y, row + x * channels);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < settings.threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace cl
