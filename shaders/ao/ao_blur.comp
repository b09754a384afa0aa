#version 450 core
// Depth- and normal-aware blur of the obscurance over (2r+1)² pixels: it merges the n×n
// interleaved rotations of neighbouring pixels without bleeding across edges. Weights:
// exp(−(Δz / (0.05 z))²) · max(0, n·n′)^8; background and off-image pixels take no part.
#include "common/frame.glsl"
#include "common/ao_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D viewDepth;
layout(binding = 1) uniform sampler2D worldNormal;
layout(binding = 2) uniform sampler2D rawAo;
layout(binding = 0, r32f) uniform writeonly image2D outAo;  // full frame, window coordinates

layout(location = 0) uniform ivec4 region;  // origin and size, window coordinates

void main() {
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(local, region.zw))) return;
  ivec2 p = region.xy + local;
  float d = texelFetch(viewDepth, p, 0).r;
  float O = 1.0;
  if (d > 0.0) {
    vec3 n = texelFetch(worldNormal, p, 0).xyz;
    int r = ao.counts.z, period = ao.counts.y;
    // Where the window is one pixel wider than a whole number of interleave periods, its two
    // end columns (rows) show the same rotation: each at half weight, every rotation counts once.
    float ends = (period > 1 && (2 * r + 1) % period == 1) ? 0.5 : 1.0;
    float sum = 0.0, weights = 0.0;
    for (int j = -r; j <= r; ++j) {
      float row = abs(j) == r ? ends : 1.0;
      for (int i = -r; i <= r; ++i) {
        ivec2 q = p + ivec2(i, j);
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, frame.imageSize.xy))) continue;
        float dq = texelFetch(viewDepth, q, 0).r;
        if (dq <= 0.0) continue;
        float z = (dq - d) / (0.05 * d);
        float c = max(dot(n, texelFetch(worldNormal, q, 0).xyz), 0.0);
        float c2 = c * c, c4 = c2 * c2;
        float w = exp(-z * z) * c4 * c4 * row * (abs(i) == r ? ends : 1.0);
        sum += w * texelFetch(rawAo, q, 0).r;
        weights += w;
      }
    }
    O = clamp(weights > 0.0 ? sum / weights : texelFetch(rawAo, p, 0).r, 0.0, 1.0);
  }
  imageStore(outAo, p, vec4(O));
}
