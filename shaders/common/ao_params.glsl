// Parameters of the ambient pass, shared with node/passes/ao_params.hpp (std140, binding 1).
layout(std140, binding = 1) uniform AoParams {
  vec4 shape;    // x: R (world), y: falloff exponent p, z: bias (fraction of R), w: reach (px)
  ivec4 counts;  // x: N, y: interleave n, z: blur radius, w: method
  ivec4 layers;  // x: 1 with the second depth layer (viewDepthBack), y: steps per direction
}
ao;

// Fuzzy measure of thesis 2.1: μ(d) = min(1, (d/R)^p); no occluder within R counts as 1.
float fuzzyMeasure(float d) { return d >= ao.shape.x ? 1.0 : pow(max(d, 0.0) / ao.shape.x, ao.shape.y); }

// Pixels per world unit at view depth d (vertical, the same horizontally: square pixels).
float pixelsPerUnit(float d) { return float(frame.imageSize.y) / (2.0 * d * frame.cameraParams.y); }

// The window pixel that view-space point q projects to (q.z < 0 in front of the camera).
vec2 projectToWindow(vec3 q) {
  vec2 ndc = q.xy / (-q.z * frame.cameraParams.xy);
  return (ndc * 0.5 + 0.5) * vec2(frame.imageSize.xy);
}

// Interleaved sampling: the pixel's place in the n×n pattern (full-frame window coordinates, so
// it does not depend on the tile or band a rank owns) gives a rotation and a jitter in [0, 1).
vec2 interleaveOffsets(ivec2 pixel) {
  int n = ao.counts.y;
  int k = (pixel.x % n) + n * (pixel.y % n);
  return fract((float(k) + 0.5) * vec2(0.6180339887, 0.7548776662));
}

// GTAO's N samples as S slices of T steps each way (x: S, y: T), T the largest with 2T² ≤ N:
// slices and steps grow together. As gtaoSplit() in node/passes/ao_params.cpp.
ivec2 gtaoSplit(int samples) {
  int steps = 1;
  while (2 * (steps + 1) * (steps + 1) <= samples) ++steps;
  return ivec2(max(samples / (2 * steps), 1), steps);
}
