// Per-frame constants, shared with node/frame_constants.hpp (std140, binding 0).
layout(std140, binding = 0) uniform FrameBlock {
  mat4 viewProjection;
  mat4 view;
  mat4 inverseView;
  mat4 lightViewProjection;
  vec4 sunDirection;   // xyz: unit vector towards the sun
  vec4 sunIrradiance;  // rgb: irradiance at normal incidence
  vec4 skyRadiance;    // rgb: constant ambient radiance of the sky
  vec4 cameraParams;   // x: tan(fovY/2)·aspect, y: tan(fovY/2), z: 2^−k ≤ 1/far (G-buffer depth)
  vec4 shadowParams;   // x: depth bias (light depth units), y: normal offset (world), z: 1/size
  ivec4 imageSize;     // xy: full image size in pixels
}
frame;

const float kPi = 3.14159265358979323846;

// View-space position of the pixel centre `pixel` (GL window coordinates) at view depth d.
vec3 viewPosition(ivec2 pixel, float d) {
  vec2 ndc = (vec2(pixel) + 0.5) / vec2(frame.imageSize.xy) * 2.0 - 1.0;
  return vec3(ndc * frame.cameraParams.xy, -1.0) * d;
}
