#version 450 core
// Deferred lighting on the rank's region: Lambert sun with a PCF shadow-map test, plus the sky's
// constant ambient through the ambient transfer T of the obscurance O (AO_TRANSFER, thesis 2.3):
// L = a/π · E · max(0, n·s) · V + a · L_sky · T(O, a); the sky where nothing was hit. With a
// volume (VOLUME_ENABLED), V includes its transmittance towards the sun from the light map.
//   0 obscurance: T = O;  1 interreflection: T = O / (1 − a(1 − O));
//   2 multibounce (GTAO's fit): T = max(O, ((c₁O + c₂)O + c₃)O), cᵢ linear in a.
#include "common/frame.glsl"
#if VOLUME_ENABLED
#include "common/volume_params.glsl"
layout(binding = 8) uniform sampler3D volumeLight;  // optical depth from the sun side

// The volume's shadow: exp(−τ) of the light map at the point (beyond the map's depth, the
// whole column).
float volumeTransmittance(vec3 world) {
  vec3 uvw = (vol.lightMap * vec4(world, 1.0)).xyz;
  if (any(lessThan(uvw.xy, vec2(0.0))) || any(greaterThan(uvw.xy, vec2(1.0)))) return 1.0;
  return exp(-texture(volumeLight, uvw).r);
}
#endif

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D viewDepth;
layout(binding = 1) uniform sampler2D worldNormal;
layout(binding = 2) uniform sampler2D albedoTex;
layout(binding = 3) uniform sampler2DShadow shadowMap;
layout(binding = 4) uniform sampler2D obscuranceTex;  // full frame; unused without AO
layout(binding = 0, rgba32f) uniform writeonly image2D outColor;
layout(binding = 1, rgba32f) uniform writeonly image2D outAov;  // O, T.rgb

// x, y: the region's origin in GL window coordinates; z, w: its size.
layout(location = 0) uniform ivec4 region;

float sunVisibility(vec3 world, vec3 n) {
  vec3 p = world + n * frame.shadowParams.y;
  vec3 uvz = (frame.lightViewProjection * vec4(p, 1.0)).xyz * 0.5 + 0.5;
  if (any(lessThan(uvz, vec3(0.0))) || any(greaterThan(uvz, vec3(1.0)))) return 1.0;
  float sum = 0.0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      vec2 uv = uvz.xy + vec2(i, j) * frame.shadowParams.z;
      sum += texture(shadowMap, vec3(uv, uvz.z - frame.shadowParams.x));
    }
  return sum / 9.0;
}

vec3 transfer(float O, vec3 a) {
#if AO_TRANSFER == 1
  return O / (1.0 - a * (1.0 - O));
#elif AO_TRANSFER == 2
  // Jimenez et al. 2016, the fit of multiple bounces against the albedo.
  vec3 c1 = 2.0404 * a - 0.3324, c2 = -4.7951 * a + 0.6417, c3 = 2.7552 * a + 0.6903;
  return max(vec3(O), ((c1 * O + c2) * O + c3) * O);
#else
  return vec3(O);
#endif
}

void main() {
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(local, region.zw))) return;
  ivec2 pixel = region.xy + local;
  float d = texelFetch(viewDepth, pixel, 0).r;
  vec3 color = frame.skyRadiance.rgb;
  vec4 aov = vec4(1.0);
  if (d > 0.0) {
    vec3 n = normalize(texelFetch(worldNormal, pixel, 0).xyz);
    vec3 a = texelFetch(albedoTex, pixel, 0).rgb;
    vec3 world = (frame.inverseView * vec4(viewPosition(pixel, d), 1.0)).xyz;
    float cosTheta = max(dot(n, frame.sunDirection.xyz), 0.0);
    float v = cosTheta > 0.0 ? sunVisibility(world, n) : 0.0;
#if VOLUME_ENABLED
    if (v > 0.0) v *= volumeTransmittance(world);
#endif
#if AO_ENABLED
    float O = texelFetch(obscuranceTex, pixel, 0).r;
#else
    float O = 1.0;
#endif
    vec3 T = transfer(O, a);
    aov = vec4(O, T);
    color = a / kPi * frame.sunIrradiance.rgb * cosTheta * v + a * frame.skyRadiance.rgb * T;
  }
  imageStore(outColor, local, vec4(color, 1.0));
  imageStore(outAov, local, aov);
}
