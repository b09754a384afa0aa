// Counter-based random numbers: a PCG hash of (stream, index) per draw, so a pixel's sample k
// draws the same numbers whichever rank or tile computes it.
uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

struct Rng {
  uint stream;
  uint index;
};

Rng makeRng(uvec4 key) {
  return Rng(pcgHash(key.x ^ pcgHash(key.y ^ pcgHash(key.z ^ pcgHash(key.w)))), 0u);
}

// Uniform in [0, 1).
float next(inout Rng r) {
  uint h = pcgHash(r.stream ^ pcgHash(r.index++));
  return float(h >> 8) * (1.0 / 16777216.0);
}
