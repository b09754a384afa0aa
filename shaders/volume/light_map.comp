#version 450 core
// This brick's share of the light-space optical-depth map: for each texel (u, v), the optical
// depth of the traced box (the brick's part of the volume) along the sun's ray from the map's sun
// side (w = 0) to each slice centre w_k = (k + ½)/K, by the midpoint rule with steps of at most
// half a voxel aligned to the slice centres. Bricks partition space, so the shares add up to the
// whole volume's (an all-reduce sum in brick mode).
#include "common/frame.glsl"
#include "common/volume_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, r32f) uniform writeonly image3D outDepth;
layout(location = 0) uniform mat4 mapToWorld;  // (u, v, w, 1) → world
layout(location = 1) uniform int substeps;     // per slice, even

void main() {
  ivec3 size = imageSize(outDepth);
  ivec2 uv = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uv, size.xy))) return;
  vec2 at = (vec2(uv) + 0.5) / vec2(size.xy);
  vec3 a = (mapToWorld * vec4(at, 0.0, 1.0)).xyz, b = (mapToWorld * vec4(at, 1.0, 1.0)).xyz;
  int n = size.z * substeps;
  float h = length(b - a) / float(n);
  float tau = 0.0;
  int k = 0, half_ = substeps / 2;
  for (int i = 0; i < n; ++i) {
    if (i == k * substeps + half_) imageStore(outDepth, ivec3(uv, k++), vec4(tau));
    vec3 p = mix(a, b, (float(i) + 0.5) / float(n));
    if (all(greaterThanEqual(p, vol.boxLo.xyz)) && all(lessThan(p, vol.boxHi.xyz)))
      tau += extinctionAt(p) * h;
  }
  for (; k < size.z; ++k) imageStore(outDepth, ivec3(uv, k), vec4(tau));
}
