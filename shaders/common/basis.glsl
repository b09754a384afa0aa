// An orthonormal frame with n as its z axis (Duff et al. 2017): the columns are two tangents and
// n, so frameAround(n) * local takes a vector from n's local frame to n's space.
#ifndef CLUSTERLIGHT_BASIS_GLSL
#define CLUSTERLIGHT_BASIS_GLSL
mat3 frameAround(vec3 n) {
  float s = n.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (s + n.z);
  float b = n.x * n.y * a;
  return mat3(vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x), vec3(b, s + n.y * n.y * a, -n.y), n);
}
#endif
