#version 450 core
// The free-path sampler and ratio tracking on given rays, for the statistical tests and
// bench/freepath: invocation i traces ray i mod (ray count) with its own random stream and
// writes the distance of its first real collision (−1: none) and its transmittance estimate —
// by `what`, both (3), the distance alone (1: transmittance written as 0) or the transmittance
// alone (2: distance written as 0).
#include "common/volume_params.glsl"
#include "common/random.glsl"
#include "common/loop_budget.glsl"
#include "common/freepath.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Rays { vec4 rays[]; };  // origin, t0; direction, t1
layout(std430, binding = 1) writeonly buffer Results { vec2 results[]; };
layout(location = 0) uniform int count;
layout(location = 1) uniform int rayCount;
layout(location = 2) uniform int seed;
layout(location = 3) uniform int what;

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= count) return;
  int r = i % rayCount;
  vec4 a = rays[2 * r], b = rays[2 * r + 1];
  Rng rng = makeRng(uvec4(uint(i), uint(r), uint(seed), 0x9e3779b9u));
  float t = 0.0, T = 0.0;
  if ((what & 1) != 0) t = freePath(a.xyz, b.xyz, a.w, b.w, rng);
  if ((what & 2) != 0) T = transmittance(a.xyz, b.xyz, a.w, b.w, rng);
  results[i] = vec2(t >= kNoCollision ? -1.0 : t, T);
  flushCounters();
}
