#version 450 core
// Path tracing of the participating medium over a region or a rank's blocks: per pixel and
// sample, a camera ray from the eye through the pixel centre, clipped to the traced box and to the
// surface the G-buffer holds there; free paths by VOLUME_SAMPLER (common/freepath.glsl);
// Henyey–Greenstein scattering; the sun by next-event estimation, its transmittance by
// SHADOW_TRANSMITTANCE (and, in brick mode, the light map for the bricks nearer the sun) times the
// surfaces' shadow map; the sky where a scattered path leaves the box; Russian roulette from the third
// bounce. With FORCED_CAMERA a camera path's free path has a tentative collision on the camera
// segment by construction, weighted by the probability of one (common/freepath.glsl,
// forcedFreePath). Brick mode here is volume.brick_scattering = "single": it stops after the
// first scattering event (multiple scattering in brick mode: forward.comp).
// Accumulates Σ L.rgb and Σ T (the camera segment's transmittance, CAMERA_TRANSMITTANCE) per pixel.
// A pixel whose batch does not fit the loop budget (common/loop_budget.glsl) keeps its state — the
// next sample, the path in flight — and is continued by a resume pass over the pending pixels,
// bit for bit as if it had not stopped.
#include "common/frame.glsl"
#include "common/volume_params.glsl"
#include "common/random.glsl"
#include "common/phase.glsl"
#include "common/loop_budget.glsl"
#include "common/freepath.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

const int kMaxBatch = MAX_BATCH;  // VolumePass's largest batch of samples a dispatch

layout(binding = 0) uniform sampler2D viewDepth;
layout(binding = 3) uniform sampler2DShadow shadowMap;
layout(binding = 8) uniform sampler3D lightTotal;  // optical depth from the sun side, all bricks
layout(binding = 9) uniform sampler3D lightOwn;    // this brick's share of it
layout(binding = 0, rgba32f) uniform image2D accum;  // Σ L.rgb, Σ T at each pixel's store

layout(location = 0) uniform ivec4 region;
// (columns, ranks, rank, count): the pixels are this rank's `count` 8×8 blocks of the frame dealt
// round-robin (compositor/block_interleave.hpp), its j-th block k = j·ranks + rank stored at block
// (j mod columns, j / columns) of `accum`, rows from the top. ranks = 0: the pixels are `region`,
// stored at their offset in it.
layout(location = 1) uniform ivec4 blocks;
// x: 1 a resume pass (one invocation a pending pixel of pendingIn), y: their count.
layout(location = 2) uniform ivec2 resume;

// The pending pixels' state (by store, row-major over `accum`), the pending pixels a resume pass
// takes and those still pending after this pass (store x | y << 16), and [0] the count of the
// latter, [1] invocations that reached the driver's loop limit (an error).
layout(std430, binding = 19) buffer PendingState { uvec4 pendingState[]; };
layout(std430, binding = 20) readonly buffer PendingIn { uint pendingIn[]; };
layout(std430, binding = 21) writeonly buffer PendingOut { uint pendingOut[]; };
layout(std430, binding = 22) buffer PendingCounts { uint pendingCount[]; };

// The pixel (GL window coordinates) whose sums are kept at `store`; false past the work.
bool pixelOfStore(ivec2 store, out ivec2 pixel) {
  if (blocks.y == 0) {
    pixel = region.xy + store;
    return all(lessThan(store, region.zw));
  }
  ivec2 group = store / 8;
  int j = group.y * blocks.x + group.x;
  int k = j * blocks.y + blocks.z;
  ivec2 image = ivec2(k % blocks.x, k / blocks.x) * 8 + store % 8;
  pixel = ivec2(image.x, frame.imageSize.y - 1 - image.y);
  return j < blocks.w && all(lessThan(image, frame.imageSize.xy));
}

// The pixel this invocation traces and where its sums are kept: its own store, or in a resume
// pass its pending pixel's.
bool assignedPixel(out ivec2 pixel, out ivec2 store) {
  if (resume.x == 1) {
    uint i = gl_WorkGroupID.x * 64u + gl_LocalInvocationIndex;
    if (i >= uint(resume.y)) return false;
    store = ivec2(pendingIn[i] & 0xffffu, pendingIn[i] >> 16);
  } else {
    store = ivec2(gl_GlobalInvocationID.xy);
  }
  return pixelOfStore(store, pixel);
}

// Whether the sun reaches x past the surfaces (one tap of the shadow map).
float surfaceShadow(vec3 x) {
  vec3 uvz = (frame.lightViewProjection * vec4(x, 1.0)).xyz * 0.5 + 0.5;
  if (any(lessThan(uvz, vec3(0.0))) || any(greaterThan(uvz, vec3(1.0)))) return 1.0;
  return texture(shadowMap, vec3(uvz.xy, uvz.z - frame.shadowParams.x));
}

float sunTransmittance(vec3 x, inout Rng rng) {
  vec3 s = frame.sunDirection.xyz;
  vec2 seg = clipToBox(x, s, 0.0, kNoCollision);
  float T = shadowTransmittance(x, s, seg.x, seg.y, rng);
#if BRICK_MODE
  {
    // The bricks between x and the sun: all bricks' optical depth up to x's depth along the
    // light, less this brick's own share (which ratio tracking has just covered exactly).
    vec3 uvw = (vol.lightMap * vec4(x, 1.0)).xyz;
    if (all(greaterThanEqual(uvw.xy, vec2(0.0))) && all(lessThanEqual(uvw.xy, vec2(1.0))))
      T *= exp(-max(texture(lightTotal, uvw).r - texture(lightOwn, uvw).r, 0.0));
  }
#endif
  return T > 0.0 ? T * surfaceShadow(x) : 0.0;
}

// The streams of `pixel` (this brick's, in brick mode): sample s's path's, its camera
// transmittance's, and the pixel's own (s = 0) for the strata of its samples' first draws.
const uint kPathStream = 0u, kCameraStream = 0x5bd1e995u, kStrataStream = 0x2545f491u;
Rng sampleStream(ivec2 pixel, int s, uint purpose) {
  uint key = uint(s) | (uint(vol.cells.w) << 20);
  return makeRng(uvec4(pixel, key, uint(vol.counts.y) ^ purpose));
}

// The path state of one sample.
struct Path {
  vec3 o, d, throughput, L;
  float lo, hi;
  float depth;  // the segment's majorant optical depth (the camera's), or kNoCollision
  float u;      // the uniform of the camera's forced draw (stratified), or < 0 past it
  int bounces;
};

// Sample s's path, its stream r. With forced collisions, the uniform of its first draw is
// stratified over the pixel's n samples: sample s takes stratum (s + c) mod n, c uniform per
// pixel (`rotation`) — each sample alone a uniform draw, the n together one in every stratum.
Path cameraPath(vec3 eye, vec3 dir, vec2 seg, float depth, int s, int rotation, inout Rng r) {
#if FORCED_CAMERA
  vec3 throughput = vec3(oneMinusExp(depth));  // the probability of a tentative collision
  int n = vol.samples.x;
  float u = min((float((s + rotation) % n) + next(r)) / float(n), 0.99999994);
#else
  vec3 throughput = vec3(1.0);
  float u = -1.0;
#endif
  return Path(eye, dir, throughput, vec3(0.0), seg.x, seg.y, depth, u, 0);
}

// One bounce of path p: its free path, and at a collision the emission, the sun's share and the
// next direction. False once the path has ended (its radiance is p.L).
bool bounce(inout Path p, inout Rng rng) {
#if FORCED_CAMERA
  // A scattered path's depth is kNoCollision: the draw is then unconditioned, a plain free path.
  float t = forcedFreePath(p.o, p.d, p.lo, p.hi, p.depth, p.u >= 0.0 ? p.u : next(rng), rng);
#else
  float t = freePath(p.o, p.d, p.lo, p.hi, rng);
#endif
  if (t >= kNoCollision) {
    // A camera path that leaves unscattered adds nothing (what lies behind is seen through T),
    // as forced collisions require.
    if (p.bounces > 0) p.L += p.throughput * frame.skyRadiance.rgb;
    return false;
  }
  if (p.bounces == vol.counts.x) return false;
  vec3 x = p.o + t * p.d;
  // Collision estimator: emission where the medium absorbs, then the scattered share.
  p.L += p.throughput * (1.0 - vol.albedo.rgb) * vol.emission.rgb;
  p.throughput *= vol.albedo.rgb;
  float phase = henyeyGreenstein(dot(p.d, frame.sunDirection.xyz), vol.albedo.w);
  p.L += p.throughput * frame.sunIrradiance.rgb * phase * sunTransmittance(x, rng);
  ++p.bounces;
#if BRICK_MODE
  return false;
#endif
  if (p.bounces >= 3) {
    float q = max(max(p.throughput.r, p.throughput.g), p.throughput.b);
    if (next(rng) >= q) return false;
    p.throughput /= q;
  }
  p.d = sampleHenyeyGreenstein(p.d, vol.albedo.w, next(rng), next(rng));
  p.o = x;
  p.depth = kNoCollision;
  p.u = -1.0;
  vec2 s = clipToBox(p.o, p.d, 0.0, kNoCollision);
  p.lo = s.x;
  p.hi = s.y;
  return true;
}

// Where a pixel's batch stands: the next camera-T sample and the next path sample of the batch
// (offsets in it), the camera segment's majorant depth once the paths have begun, the path in
// flight (its stream's counter; lo, hi and depth follow from the rest).
struct Progress {
  int nextT, nextPath;
  float cameraDepth;
  bool inFlight;
  Path p;
  uint draws;
};

int storeIndex(ivec2 store) { return store.y * imageSize(accum).x + store.x; }

void saveProgress(ivec2 store, Progress g) {
  int i = 4 * storeIndex(store);
  uint flags = uint(g.nextT) | (uint(g.nextPath) << 8) | (uint(g.p.bounces) << 16) |
               (g.inFlight ? 0x80000000u : 0u);
  pendingState[i] = uvec4(floatBitsToUint(g.p.o), floatBitsToUint(g.p.u));
  pendingState[i + 1] = uvec4(floatBitsToUint(g.p.d), floatBitsToUint(g.cameraDepth));
  pendingState[i + 2] = uvec4(floatBitsToUint(g.p.throughput), g.draws);
  pendingState[i + 3] = uvec4(floatBitsToUint(g.p.L), flags);
}

Progress loadProgress(ivec2 store, vec2 seg) {
  int i = 4 * storeIndex(store);
  uvec4 a = pendingState[i], b = pendingState[i + 1], c = pendingState[i + 2];
  uvec4 d = pendingState[i + 3];
  Progress g;
  g.nextT = int(d.w & 0xffu);
  g.nextPath = int((d.w >> 8) & 0xffu);
  g.inFlight = (d.w & 0x80000000u) != 0u;
  g.cameraDepth = uintBitsToFloat(b.w);
  g.draws = c.w;
  g.p.o = uintBitsToFloat(a.xyz);
  g.p.u = uintBitsToFloat(a.w);
  g.p.d = uintBitsToFloat(b.xyz);
  g.p.throughput = uintBitsToFloat(c.xyz);
  g.p.L = uintBitsToFloat(d.xyz);
  g.p.bounces = int((d.w >> 16) & 0x7fffu);
  // As bounce() and cameraPath() left them.
  vec2 span = g.p.bounces == 0 ? seg : clipToBox(g.p.o, g.p.d, 0.0, kNoCollision);
  g.p.lo = span.x;
  g.p.hi = span.y;
  g.p.depth = g.p.bounces == 0 ? g.cameraDepth : kNoCollision;
  return g;
}

void main() {
  ivec2 pixel, store;
  if (!assignedPixel(pixel, store)) return;
  bool resuming = resume.x == 1;
  float depth = texelFetch(viewDepth, pixel, 0).r;
  vec2 ndc = (vec2(pixel) + 0.5) / vec2(frame.imageSize.xy) * 2.0 - 1.0;
  vec3 viewRay = vec3(ndc * frame.cameraParams.xy, -1.0);  // view depth 1
  vec3 eye = frame.inverseView[3].xyz;
  vec3 dir = normalize(mat3(frame.inverseView) * viewRay);
  float surface = depth > 0.0 ? depth * length(viewRay) : kNoCollision;
  vec2 seg = clipToBox(eye, dir, 0.0, surface);
  vec4 acc = vol.counts.z == 0 && !resuming ? vec4(0.0) : imageLoad(accum, store);
  int batch = vol.counts.w;
  bool pending = false;
  if (seg.y > seg.x) {
    Progress g;
    if (resuming) {
      g = loadProgress(store, seg);
    } else {
      g.nextT = g.nextPath = 0;
      g.inFlight = false;
      g.cameraDepth = kNoCollision;
      g.draws = 0u;
    }
    // Streams per pixel, sample and brick: the bricks' estimates of one pixel are independent,
    // so the expectation of their over-composite is the composite of their expectations. A
    // sample's path and its camera transmittance, if it takes one, have a stream each. The camera
    // ray is the same at every sample of the pixel: samples i·e (e = vol.samples.y) take
    // its transmittance for the e samples from there (fewer at the end), an unbiased estimate of
    // their sum whatever the batches.
    int every = vol.samples.y;
    for (; g.nextT < batch && loopBudgetLeft(); ++g.nextT) {
      ++nLoop;
      int s = vol.counts.z + g.nextT;
      if (s % every == 0) {
        Rng c = sampleStream(pixel, s, kCameraStream);
        float stands = float(min(every, vol.samples.x - s));
        acc.a += stands * transmittance(eye, dir, seg.x, seg.y, c);
      }
    }
    // The camera segment's majorant optical depth, once for all its samples (forced collisions).
#if FORCED_CAMERA
    if (g.nextT == batch && g.nextPath == 0 && !g.inFlight && loopBudgetLeft())
      g.cameraDepth = majorantDepth(eye, dir, seg.x, seg.y);
#endif
    // The batch's paths one after another in one loop of bounces: a path that ends hands its
    // invocation to the next sample at once, so on SIMD hardware the lanes of a group wait for
    // the longest pixel's batch of paths, not for the longest path of every sample.
    Rng strata = sampleStream(pixel, 0, kStrataStream);
    int rotation = min(int(next(strata) * float(vol.samples.x)), vol.samples.x - 1);
    Rng r = sampleStream(pixel, vol.counts.z + g.nextPath, kPathStream);
    r.index = g.draws;
    for (int guard = 0; guard < 100000 * kMaxBatch && g.nextT == batch; ++guard) {
      ++nLoop;
      if (g.nextPath == batch || !loopBudgetLeft()) break;
      if (!g.inFlight) {
        int s = vol.counts.z + g.nextPath;
        r = sampleStream(pixel, s, kPathStream);
        g.p = cameraPath(eye, dir, seg, g.cameraDepth, s, rotation, r);
        g.inFlight = true;
      }
      if (bounce(g.p, r)) continue;
      acc.rgb += g.p.L;
      g.inFlight = false;
      ++g.nextPath;
    }
    pending = g.nextT < batch || g.nextPath < batch;
    if (pending) {
      g.draws = r.index;
      saveProgress(store, g);
      pendingOut[atomicAdd(pendingCount[0], 1u)] = uint(store.x) | (uint(store.y) << 16);
    }
  } else {
    acc.a += float(batch);
  }
  imageStore(accum, store, acc);
  if (loopLimitReached()) atomicAdd(pendingCount[1], 1u);
  flushCounters();
}
