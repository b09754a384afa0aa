#version 450 core
// The free-path sampler and ratio tracking on given rays, for the statistical tests and
// bench/freepath: invocation i traces ray i mod (ray count) with its own random stream and
// writes the distance of its first real collision (−1: none) and its transmittance estimate.
#include "common/volume_params.glsl"
#include "common/random.glsl"
#include "common/freepath.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Rays { vec4 rays[]; };  // origin, t0; direction, t1
layout(std430, binding = 1) writeonly buffer Results { vec2 results[]; };
layout(location = 0) uniform int count;
layout(location = 1) uniform int rayCount;
layout(location = 2) uniform int seed;

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= count) return;
  int r = i % rayCount;
  vec4 a = rays[2 * r], b = rays[2 * r + 1];
  Rng rng = makeRng(uvec4(uint(i), uint(r), uint(seed), 0x9e3779b9u));
  float t = freePath(a.xyz, b.xyz, a.w, b.w, rng);
  float T = transmittance(a.xyz, b.xyz, a.w, b.w, rng);
  results[i] = vec2(t >= kNoCollision ? -1.0 : t, T);
  flushCounters();
}
