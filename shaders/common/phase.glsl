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
  // An orthonormal frame about dir (Duff et al. 2017).
  float sgn = dir.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (sgn + dir.z);
  float b = dir.x * dir.y * a;
  vec3 t = vec3(1.0 + sgn * dir.x * dir.x * a, sgn * b, -sgn * dir.x);
  vec3 bt = vec3(b, sgn + dir.y * dir.y * a, -dir.y);
  return normalize(sinTheta * (cos(phi) * t + sin(phi) * bt) + cosTheta * dir);
}
