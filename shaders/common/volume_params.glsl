// Parameters of the participating medium, shared with node/passes/volume_params.hpp (std140,
// binding 4), and the density and majorant look-ups. Texel space: q = world / voxel + offset, the
// density texel i covering [i, i + 1) (its voxel centre at i + ½); majorant cell c covers
// [c·s, (c + 1)·s) (node/scene/majorant_grid.hpp).
#ifndef MAJORANT_RUNS
#define MAJORANT_RUNS 0
#endif
#ifndef CAMERA_TRANSMITTANCE
#define CAMERA_TRANSMITTANCE 1
#endif
#ifndef SHADOW_TRANSMITTANCE
#define SHADOW_TRANSMITTANCE 1
#endif
// A control grid is bound where an estimator on it is on (and the sampler is not the raymarch).
#define CONTROL_GRID                                                                     \
  (VOLUME_SAMPLER != 1 && (CAMERA_TRANSMITTANCE == 2 || CAMERA_TRANSMITTANCE == 3 ||     \
                           SHADOW_TRANSMITTANCE == 2 || SHADOW_TRANSMITTANCE == 3))
#ifndef CONTROL_RUNS
#define CONTROL_RUNS 0
#endif
#ifndef FORCED_CAMERA
#define FORCED_CAMERA 0  // 1: camera paths forced to a tentative collision (volume.comp)
#endif
#if VOLUME_SAMPLER == 1
#undef FORCED_CAMERA
#define FORCED_CAMERA 0  // the raymarch has no majorant process
#endif
#ifndef BRICK_MODE
#define BRICK_MODE 0  // 1: the volume is a brick of brick mode (vol.cells.w > 0)
#endif

layout(std140, binding = 4) uniform VolumeParams {
  vec4 worldToTexel;  // xyz: texel coordinate of the world origin, w: 1 / voxel size
  vec4 texels;        // xyz: density texels, w: majorant cell edge s (texels)
  vec4 boxLo;         // xyz: the world box traced (volume ∩ brick), w: σ_t per unit density
  vec4 boxHi;         // w: the global majorant σ̄ of the box (extinction units)
  vec4 albedo;        // rgb: single-scattering albedo, w: HG g
  vec4 emission;      // rgb: emission, w: raymarch step (world)
  ivec4 cells;        // xyz: majorant cells, w: 0 in tile mode, 1 + brick in brick mode
  ivec4 counts;       // x: max bounces, y: seed, z: first sample of this batch, w: batch size
  ivec4 controlCells; // xyz: control cells (residual ratio tracking)
  vec4 control;       // x: control cell edge (texels), y: residual rate k
  mat4 lightMap;      // world → light-map texture coordinates [0, 1]³
  ivec4 samples;      // x: samples a pixel takes in all, y: camera T at one sample in y
}
vol;

layout(binding = 6) uniform sampler3D densityTex;   // trilinear
layout(binding = 7) uniform sampler3D majorantTex;  // per cell: majorant, reach, lower bound
#if CONTROL_GRID
layout(binding = 10) uniform sampler3D controlTex;  // per cell: control, residual bound, reach
#endif

// Work counters, as 64-bit pairs (low, high): look-ups, tentative collisions, DDA steps, paths,
// real collisions.
layout(std430, binding = 5) buffer VolumeCounters { uint counter[10]; };
uint nLookups = 0u, nTentative = 0u, nDda = 0u, nPaths = 0u, nReal = 0u;

void addCounter(int i, uint v) {
  if (v == 0u) return;
  uint before = atomicAdd(counter[2 * i], v);
  if (before + v < before) atomicAdd(counter[2 * i + 1], 1u);
}

void flushCounters() {
  addCounter(0, nLookups);
  addCounter(1, nTentative);
  addCounter(2, nDda);
  addCounter(3, nPaths);
  addCounter(4, nReal);
}

vec3 toTexel(vec3 world) { return world * vol.worldToTexel.w + vol.worldToTexel.xyz; }

// σ_t at a world position: one filtered fetch.
float extinctionAt(vec3 world) {
  ++nLookups;
  return vol.boxLo.w * texture(densityTex, toTexel(world) / vol.texels.xyz).r;
}

// A cell's σ_t majorant, the reach of its run of equal majorants (node/scene/majorant_grid.hpp)
// and its σ_t lower bound (of the run's cells). MAJORANT_RUNS 0: every reach is 1.
vec3 cellMajorant(ivec3 cell) {
  vec3 m = texelFetch(majorantTex, cell, 0).rgb;
  return vec3(vol.boxLo.w * m.r, MAJORANT_RUNS != 0 ? m.g : 1.0, vol.boxLo.w * m.b);
}

#if CONTROL_GRID
// A control cell's σ_t control, σ_t residual bound and run reach (node/scene/control_grid.hpp).
vec3 cellControl(ivec3 cell) {
  vec3 c = texelFetch(controlTex, cell, 0).rgb;
  return vec3(vol.boxLo.w * c.r, vol.boxLo.w * c.g, CONTROL_RUNS != 0 ? c.b : 1.0);
}
#endif

// The parameter interval of ray o + t·d inside the box [boxLo, boxHi], within [lo, hi]. Along an
// axis the ray does not move on — |d| under 10⁻⁶: a camera ray in a split plane, whose direction
// the view matrix's rounding tilts by 10⁻⁸, moves less than a float's spacing across any brick —
// every t lies in the slab if `stillInside`, else if o lies in it, faces included (the slab test's
// 0 · ∞ would be NaN for o on a face, and a tilt of 10⁻⁸ would leave a brick that the kd-tree's
// lookup, blind to it, never leaves).
vec2 rayBoxSpan(vec3 o, vec3 d, vec3 boxLo, vec3 boxHi, float lo, float hi, bool stillInside) {
  const float kFar = 1e30;
  vec3 inv = 1.0 / d;
  vec3 a = (boxLo - o) * inv, b = (boxHi - o) * inv;
  vec3 near = min(a, b), far = max(a, b);
  bvec3 still = lessThan(abs(d), vec3(1e-6));
  bvec3 inSlab = bvec3(step(boxLo, o) * step(o, boxHi));
  if (stillInside) inSlab = bvec3(true);
  near = mix(near, mix(vec3(kFar), vec3(-kFar), inSlab), still);
  far = mix(far, mix(vec3(-kFar), vec3(kFar), inSlab), still);
  return vec2(max(max(max(near.x, near.y), near.z), lo), min(min(min(far.x, far.y), far.z), hi));
}

#ifndef ROUTED_PATHS
// 1 (forward.comp): every path traced here was routed to this brick by the kd-tree, so along an
// axis it does not move on it stays in the brick's slab — a ray in a split plane, from a camera on
// it, whatever the traced box's rounding of the plane says.
#define ROUTED_PATHS 0
#endif

// The parameter interval of ray o + t·d (d unit) inside the traced box, within [lo, hi].
vec2 clipToBox(vec3 o, vec3 d, float lo, float hi) {
  return rayBoxSpan(o, d, vol.boxLo.xyz, vol.boxHi.xyz, lo, hi, ROUTED_PATHS != 0);
}
