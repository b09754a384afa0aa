#pragma once
// Ground truth for the ambient pass (thesis 2.1–2.3), traced with Embree from the G-buffer's own
// surface points — the same points, normals, R and fuzzy measure μ as the screen-space methods:
//  - "ao": the cosine-weighted obscurance O = (1/π)∫ μ(d(ω)) cos θ dω (d beyond R: μ = 1);
//  - "volume": the free fraction of the tangent sphere (centre x + R·n) seen from x,
//    (1/(4πR³))∫ min(d, 2R cos θ)³ dω — what the volumetric methods estimate;
//  - "transfer.R/G/B": the interreflection under a constant ambient of 1 that thesis 2.3's W
//    approximates: a cosine-sampled walk; no occluder within R adds 1, an occluder at d adds μ(d)
//    and continues from it with weight (1 − μ(d))·a(occluder) (Russian roulette).
// Each pixel takes batches of 64 stratified rays until the 95 % half-width of every estimate (from
// the spread of the batch means) is below the target, or the ray limit; "*.error" channels hold
// those half-widths, "rays" the count of obscurance rays (the volume takes as many again, the
// walk its bounces).
#include <vector>

#include "compositor/fragment.hpp"
#include "compositor/image.hpp"
#include "core/region.hpp"
#include "node/reference/embree_scene.hpp"
#include "node/settings/settings.hpp"

namespace cl {

struct AoReferenceSettings {
  double targetError = 0.01;  // 95 % half-width, absolute (O, W ≤ 1)
  int minRays = 512;          // 8 batches of 64 stratified rays
  int maxRays = 16384;
  int threads = 1;
  unsigned seed = 1;
};

[[nodiscard]] const std::vector<std::string>& aoReferenceChannels();

// `gbuffer` is the full frame in gbufferLayout() (rows from the top); the result covers `region`.
[[nodiscard]] compositor::Image referenceAo(const Config& config, const EmbreeScene& scene,
                                            const compositor::Fragment& gbuffer,
                                            const Region& region,
                                            const AoReferenceSettings& settings);

}  // namespace cl
