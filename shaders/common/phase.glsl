#include "common/basis.glsl"

// Henyey–Greenstein phase function, normalised over the sphere; cosTheta between the propagation
// directions before and after scattering.
float henyeyGreenstein(float cosTheta, float g) {
  float denom = 1.0 + g * g - 2.0 * g * cosTheta;
  return (1.0 - g * g) / (4.0 * 3.14159265358979 * denom * sqrt(denom));
}

// A propagation direction after scattering from `dir`, distributed as the phase function.
vec3 sampleHenyeyGreenstein(vec3 dir, float g, float u1, float u2) {
  float cosTheta;
  if (abs(g) < 1e-3) {
    cosTheta = 1.0 - 2.0 * u1;
  } else {
    float s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u1);
    cosTheta = clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
  }
  float sinTheta = sqrt(max(0.0, 1.0 - cosTheta * cosTheta));
  float phi = 6.28318530718 * u2;
  return normalize(frameAround(dir) * vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta));
}
