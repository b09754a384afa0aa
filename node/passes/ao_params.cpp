#include "node/passes/ao_params.hpp"

#include <algorithm>

namespace cl {

AoBlock aoBlock(const AoSettings& s, int imageHeight) {
  AoBlock b;
  b.shape = glm::vec4(s.radius, s.falloffExponent, s.bias,
                      static_cast<float>(s.reachPixels(imageHeight)));
  b.counts = glm::ivec4(s.samples, s.interleave, s.blurRadius, static_cast<int>(s.method));
  b.layers = glm::ivec4(s.readsSecondLayer() ? 1 : 0, s.marchSteps(), 0, 0);
  return b;
}

GtaoSplit gtaoSplit(int samples) {
  int steps = 1;
  while (2 * (steps + 1) * (steps + 1) <= samples) ++steps;
  return {std::max(samples / (2 * steps), 1), steps};
}

int aoFetchesPerPixel(const AoSettings& s) {
  if (s.method == AoMethod::kOff) return 0;
  int fetches = 2;
  if (s.method == AoMethod::kGtao) {
    const GtaoSplit g = gtaoSplit(s.samples);
    fetches += 2 * (2 * g.slices * g.steps);
  } else {
    fetches += 2 * s.samples;
    // The second layer's depth, read where a sample lies beyond R behind the first.
    if (s.readsSecondLayer()) fetches += s.samples;
  }
  if (s.blurRadius > 0) {
    const int taps = (2 * s.blurRadius + 1) * (2 * s.blurRadius + 1);
    fetches += 2 + 3 * taps;
  }
  return fetches;
}

}  // namespace cl
