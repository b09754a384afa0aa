#version 450 core
// Brick mode's multiple scattering by path forwarding (docs/exactness.md): a wavefront kernel that
// traces paths through this rank's brick of the medium and appends those that leave it into
// another brick to one outgoing queue, each tagged with the rank that owns where it goes (the
// kd-tree's nodes, every rank has them). Three kinds of path, each with its own random stream
// keyed by (pixel, sample, kind, bounce, seed) and its draw counter carried along:
//  0 the camera's (or a scattered) path: free paths by VOLUME_SAMPLER against this brick's block,
//    a fresh free path in each brick it enters (the exponential is memoryless, so this is exact);
//    at a collision the emission, then next-event estimation (a kind-2 path), Henyey–Greenstein
//    scattering, Russian roulette from the third bounce, as in tile mode (volume.comp); the sky
//    where a scattered path leaves the volume's box;
//  1 the camera segment's transmittance (one sample in vol.samples.y, standing for those up to the
//    next, as in tile mode): CAMERA_TRANSMITTANCE in each brick, the product of the bricks'
//    independent unbiased estimates carried (unbiased), (1 − T) times the samples it stands for
//    deposited where it ends;
//  2 a shadow ray to the sun: its contribution (throughput × sun × phase × the surfaces' shadow
//    map at the collision) times SHADOW_TRANSMITTANCE in each brick, deposited where it leaves
//    the volume.
// A camera path that crosses a brick without a collision leaves it with its segment, at the same
// point: the two travel as one record (kind 3) and are traced on as kinds 0 and 1.
// Job 0 makes the camera paths of a batch of samples for every pixel whose ray enters the volume
// in this brick (the composited depth clips them); job 1 traces an incoming queue. Deposits are
// added in 64-bit fixed point (2⁻²⁴), so their sum is exact and does not depend on the order.
#define ROUTED_PATHS 1
#include "common/frame.glsl"
#include "common/volume_params.glsl"
#include "common/random.glsl"
#include "common/phase.glsl"
#include "common/loop_budget.glsl"
#include "common/freepath.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D viewDepth;
layout(binding = 3) uniform sampler2DShadow shadowMap;

// The kd-tree: an inner node splits `axis` at `split` (children left, right); a leaf has axis −1
// and its brick in `left`.
struct KdNode {
  int axis;
  float split;
  int left, right;
};
layout(std430, binding = 11) readonly buffer KdNodes { KdNode nodes[]; };
// Paths, three words of 16 bytes each (packPath).
layout(std430, binding = 12) readonly buffer Incoming { uvec4 incoming[]; };
layout(std430, binding = 13) writeonly buffer Outgoing { uvec4 outgoing[]; };
layout(std430, binding = 14) writeonly buffer OutgoingRank { uint outgoingRank[]; };
// Per pixel (GL rows) 4 channels (L.rgb, 1 − T) × (low, high) words of a 64-bit sum.
layout(std430, binding = 15) buffer Deposits { uint deposit[]; };
// [0] outgoing paths, [1] outgoing past the capacity (an error), [2..4] launched by kind,
// [5..7] ended by kind, [8] lost (no brick found beyond this one), [9] suspended, [10] deposits,
// [11] arrivals in a third brick or later, [12] deposit records, [13] invocations that reached
// the driver's loop limit (loop_budget.glsl: an error).
layout(std430, binding = 16) buffer ForwardCounters { uint forwardCount[]; };
// Deposits as records (records.x = 1): an item's sum (L.rgb, 1 − T) and its pixel, for the
// pixel's owner, in place of the accumulation.
layout(std430, binding = 17) writeonly buffer Records { vec4 recordSum[]; };
layout(std430, binding = 18) writeonly buffer RecordPixels { uint recordPixel[]; };
// x: 1 records, 0 the accumulation; y: the records' capacity.
layout(location = 4) uniform ivec4 records;

// x: job (0 camera, 1 incoming), y: first row or path, z: rows or invocations, w: this rank.
layout(location = 0) uniform ivec4 job;
// x: camera job: the batch's first sample; incoming job: the queue's length. y: outgoing capacity
// (paths); z: outputs of one item before its path is suspended (to this rank's next round);
// w: samples a camera invocation traces, or incoming paths an invocation traces.
layout(location = 1) uniform ivec4 limits;
// Camera job: the batch's samples a pixel (its invocations' z takes them limits.w at a time).
layout(location = 5) uniform int batchSamples;
// The whole volume's box; w of lo: the distance past a brick's face at which the next brick is
// looked up.
layout(location = 2) uniform vec4 wholeLo;
layout(location = 3) uniform vec4 wholeHi;

const uint kCamera = 0u, kTransmittance = 1u, kShadow = 2u;
// What this build of the kernel traces (FORWARD_WORK, bits): 1 kind-0 paths, 2 camera segments,
// 4 shadow rays, 8 camera jobs. On llvmpipe a branch no lane takes still runs (masked), so the
// host traces each kind of incoming path with a build that holds only the code that kind needs.
#ifndef FORWARD_WORK
#define FORWARD_WORK 15
#endif
const bool kTracesPaths = (FORWARD_WORK & 1) != 0, kTracesSegments = (FORWARD_WORK & 2) != 0;
const bool kTracesShadows = (FORWARD_WORK & 4) != 0, kCameraJobs = (FORWARD_WORK & 8) != 0;
// Kind 3 travels only between bricks: a camera path that crossed this brick without a collision
// together with its segment (both leave where the ray does): throughput 1, so `weight` carries
// the segment's T (x), its random stream's counter (y, as a float: exact below 2²⁴) and the samples
// it stands for (z).
const uint kCameraAndSegment = 3u;

struct Path {
  vec3 pos;
  float remaining;  // ray length to the surface the camera sees (kNoCollision: none)
  vec3 dir;
  vec3 weight;  // throughput (kind 0), T and the samples it stands for (kind 1, x and z),
                // contribution (kind 2)
  uint pixel;   // y · width + x, GL rows
  uint sampleIndex;
  uint kind;
  uint bounce;  // kind 0: scattering events so far; kind 2: the event it was sent from
  uint draws;   // its random stream's counter
  uint hops;    // bricks entered after the first (saturating at 7)
};

// Octahedral map of a unit vector to [−1, 1]² and back (32-bit floats: about 10⁻⁷ rad).
vec2 octEncode(vec3 d) {
  d /= abs(d.x) + abs(d.y) + abs(d.z);
  vec2 e = d.xy;
  if (d.z < 0.0) e = (1.0 - abs(d.yx)) * vec2(d.x >= 0.0 ? 1.0 : -1.0, d.y >= 0.0 ? 1.0 : -1.0);
  return e;
}
vec3 octDecode(vec2 e) {
  vec3 d = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  if (d.z < 0.0) d.xy = (1.0 - abs(d.yx)) * vec2(d.x >= 0.0 ? 1.0 : -1.0, d.y >= 0.0 ? 1.0 : -1.0);
  return normalize(d);
}

// 48 bytes: position, remaining length, direction (2 floats), weight, pixel, (sample 16 bits,
// kind 2, bounce 11 — the config's ranges —, hops 3), stream counter.
void packPath(Path p, uint slot) {
  vec2 e = octEncode(p.dir);
  uint meta = p.sampleIndex | (p.kind << 16) | (p.bounce << 18) | (p.hops << 29);
  outgoing[3u * slot] = uvec4(floatBitsToUint(p.pos), floatBitsToUint(p.remaining));
  outgoing[3u * slot + 1u] = uvec4(floatBitsToUint(e), floatBitsToUint(p.weight.xy));
  outgoing[3u * slot + 2u] = uvec4(floatBitsToUint(p.weight.z), p.pixel, meta, p.draws);
}
Path unpackPath(uint slot) {
  uvec4 a = incoming[3u * slot], b = incoming[3u * slot + 1u], c = incoming[3u * slot + 2u];
  Path p;
  p.pos = uintBitsToFloat(a.xyz);
  p.remaining = uintBitsToFloat(a.w);
  p.dir = octDecode(uintBitsToFloat(b.xy));
  p.weight = vec3(uintBitsToFloat(b.zw), uintBitsToFloat(c.x));
  p.pixel = c.y;
  p.sampleIndex = c.z & 0xffffu;
  p.kind = (c.z >> 16) & 3u;
  p.bounce = (c.z >> 18) & 0x7ffu;
  p.hops = c.z >> 29;
  p.draws = c.w;
  return p;
}

Rng streamOf(Path p) {
  uint w = uint(frame.imageSize.x);
  uint key = p.sampleIndex | (p.kind << 16) | (p.bounce << 18);
  Rng r = makeRng(uvec4(p.pixel % w, p.pixel / w, key, uint(vol.counts.y) | 0x80000000u));
  r.index = p.draws;
  return r;
}

uint outputs = 0u;  // the current item's outgoing paths
// Counts and deposits are kept per invocation and added to the buffers once at its end (or when
// the pixel changes): llvmpipe serialises atomics, and one a path event would cost more than the
// tracing.
uint launchedBy[3] = uint[3](0u, 0u, 0u), endedBy[3] = uint[3](0u, 0u, 0u);
uint nSuspended = 0u, nDeposits = 0u, nLost = 0u, nDeep = 0u;
uint pendingPixel = 0xffffffffu;
vec4 pending = vec4(0.0);  // L.rgb, 1 − T

void send(Path p, int rank) {
  ++outputs;
  uint slot = atomicAdd(forwardCount[0], 1u);
  if (slot >= uint(limits.y)) {
    atomicAdd(forwardCount[1], 1u);  // the host sizes jobs so that this cannot happen
    return;
  }
  packPath(p, slot);
  outgoingRank[slot] = uint(rank);
}

void ended(Path p) {
  // Constant indices: a dynamically indexed local array would live in memory on llvmpipe.
  if (p.kind == kCamera || p.kind == kCameraAndSegment) ++endedBy[0];
  if (p.kind == kTransmittance || p.kind == kCameraAndSegment) ++endedBy[1];
  if (p.kind == kShadow) ++endedBy[2];
}

// Adds v to channel c of a pixel's 64-bit fixed-point sum (two's complement, 24 fraction bits).
void depositChannel(uint pixel, uint c, float v) {
  if (v == 0.0) return;
  float a = abs(v) * 16777216.0;
  float highF = floor(a * (1.0 / 4294967296.0));
  float lowF = a - highF * 4294967296.0;  // exact (a and highF · 2³² share a's scale)
  uint low = uint(lowF) + (fract(lowF) >= 0.5 ? 1u : 0u), high = uint(highF);
  if (v < 0.0) {
    low = ~low + 1u;
    high = ~high + (low == 0u ? 1u : 0u);
  }
  uint i = 8u * pixel + 2u * c;
  uint before = atomicAdd(deposit[i], low);
  atomicAdd(deposit[i + 1u], high + (before + low < before ? 1u : 0u));
}

void flushPending() {
  if (pendingPixel == 0xffffffffu) return;
  for (uint c = 0u; c < 4u; ++c) depositChannel(pendingPixel, c, pending[c]);
  pending = vec4(0.0);
}

// Adds (L.rgb, 1 − T) to the current item's sum: every deposit of an item is its pixel's.
vec4 itemSum = vec4(0.0);
void depositAt(vec4 v) {
  itemSum += v;
  nDeposits += any(notEqual(v, vec4(0.0))) ? 1u : 0u;
}

// The item's sum into its pixel's pending sums (flushed to the buffer when another pixel's come).
void endItem(uint pixel) {
  if (records.x == 1) {
    if (any(notEqual(itemSum, vec4(0.0)))) {
      uint slot = atomicAdd(forwardCount[12], 1u);
      if (slot < uint(records.y)) {
        recordSum[slot] = itemSum;
        recordPixel[slot] = pixel;
      } else {
        atomicAdd(forwardCount[1], 1u);
      }
    }
    itemSum = vec4(0.0);
    return;
  }
  if (pixel != pendingPixel) {
    flushPending();
    pendingPixel = pixel;
  }
  pending += itemSum;
  itemSum = vec4(0.0);
}

void flushAll() {
  flushPending();
  for (int k = 0; k < 3; ++k) {
    if (launchedBy[k] != 0u) atomicAdd(forwardCount[2 + k], launchedBy[k]);
    if (endedBy[k] != 0u) atomicAdd(forwardCount[5 + k], endedBy[k]);
  }
  if (nLost != 0u) atomicAdd(forwardCount[8], nLost);
  if (nSuspended != 0u) atomicAdd(forwardCount[9], nSuspended);
  if (nDeposits != 0u) atomicAdd(forwardCount[10], nDeposits);
  if (nDeep != 0u) atomicAdd(forwardCount[11], nDeep);
  flushCounters();
}

bool insideWhole(vec3 p) {
  return all(greaterThanEqual(p, wholeLo.xyz)) && all(lessThanEqual(p, wholeHi.xyz));
}

int brickAt(vec3 p) {
  int n = 0;
  for (int guard = 0; guard < 64 && nodes[n].axis >= 0; ++guard) {
    ++nLoop;
    KdNode node = nodes[n];
    float c = node.axis == 0 ? p.x : (node.axis == 1 ? p.y : p.z);
    n = c < node.split ? node.left : node.right;
  }
  return nodes[n].left;
}

// The rank whose brick a ray at q along d enters (looked up a small distance past q, doubled
// while that is still this brick); −1 once it leaves the volume; −2 if no other brick is found.
int nextRank(vec3 q, vec3 d) {
  float nudge = wholeLo.w;
  for (int k = 0; k < 12; ++k, nudge *= 2.0) {
    ++nLoop;
    vec3 probe = q + nudge * d;
    if (!insideWhole(probe)) return -1;
    int b = brickAt(probe);
    if (b != job.w) return b;
  }
  return -2;
}

// Where a path's traced interval in this brick ends: its far end, or where it stands (a path
// that misses the box, by rounding at a face, is looked up again from there).
float exitOf(vec2 seg) { return seg.y > seg.x ? seg.y : 0.0; }

// Past this brick at parameter t: forwarded to the next brick's rank (or, suspended, to this
// rank's next round), or ended at the volume's boundary with what the kind deposits there. The
// kernel's one call site of it (and of send): on llvmpipe every call is inlined and both sides of
// a divergent branch run, so a loop holds each piece of code once.
void leave(Path p, float t, bool suspended) {
  vec3 q = p.pos + t * p.dir;
  int rank = suspended ? job.w : nextRank(q, p.dir);
  if (suspended) ++nSuspended;
  if (rank >= 0) {
    p.pos = q;
    if (p.remaining < kNoCollision) p.remaining = max(p.remaining - t, 0.0);
    if (!suspended) p.hops = min(p.hops + 1u, 7u);
    send(p, rank);
    return;
  }
  if (rank == -2) ++nLost;
  if (p.kind == kTransmittance || p.kind == kCameraAndSegment)
    depositAt(vec4(0.0, 0.0, 0.0, p.weight.z * (1.0 - p.weight.x)));
  else if (p.kind == kShadow)
    depositAt(vec4(p.weight, 0.0));
  else if (p.bounce > 0u)
    depositAt(vec4(p.weight * frame.skyRadiance.rgb, 0.0));
  ended(p);
}

float surfaceShadow(vec3 x) {
  vec3 uvz = (frame.lightViewProjection * vec4(x, 1.0)).xyz * 0.5 + 0.5;
  if (any(lessThan(uvz, vec3(0.0))) || any(greaterThan(uvz, vec3(1.0)))) return 1.0;
  return texture(shadowMap, vec3(uvz.xy, uvz.z - frame.shadowParams.x));
}

// Statuses of a piece of tracing: it goes on here, it ended (counted), it leaves the brick at
// `exitT`, it is suspended to this rank's next round.
const int kGoesOn = 0, kEnded = 1, kLeaves = 2, kSuspend = 3;

// The camera's segment (kind 1) through this brick: CAMERA_TRANSMITTANCE to the brick's exit or
// the surface; ended with its deposit (1 − T) short of the volume's edge.
int traceTransmittance(inout Path p, out float exitT) {
  Rng rng = streamOf(p);
  vec2 seg = clipToBox(p.pos, p.dir, 0.0, p.remaining);
  if (seg.y > seg.x) p.weight.x *= transmittance(p.pos, p.dir, seg.x, seg.y, rng);
  p.draws = rng.index;
  exitT = exitOf(seg);
  if (p.weight.x == 0.0 || (seg.y > seg.x && seg.y >= p.remaining)) {
    depositAt(vec4(0.0, 0.0, 0.0, p.weight.z * (1.0 - p.weight.x)));
    ended(p);
    return kEnded;
  }
  return kLeaves;
}

// A shadow ray (kind 2) through this brick: SHADOW_TRANSMITTANCE to the exit.
int traceShadow(inout Path p, out float exitT) {
  Rng rng = streamOf(p);
  vec2 seg = clipToBox(p.pos, p.dir, 0.0, kNoCollision);
  if (seg.y > seg.x) p.weight *= shadowTransmittance(p.pos, p.dir, seg.x, seg.y, rng);
  p.draws = rng.index;
  exitT = exitOf(seg);
  if (all(equal(p.weight, vec3(0.0)))) {
    ended(p);
    return kEnded;
  }
  return kLeaves;
}

// One free path of a kind-0 path in this brick; at a collision `shadow` (hasShadow) is the
// shadow ray it sends.
int stepPath(inout Path p, inout Rng rng, out Path shadow, out bool hasShadow, out float exitT) {
  hasShadow = false;
  exitT = 0.0;
  // Enough outputs for one item, or loop iterations for this invocation.
  if (outputs >= uint(limits.z) || !loopBudgetLeft()) return kSuspend;
  vec2 seg = clipToBox(p.pos, p.dir, 0.0, p.remaining);
  float t = freePath(p.pos, p.dir, seg.x, seg.y, rng);
  p.draws = rng.index;
  if (t >= kNoCollision) {
    exitT = exitOf(seg);
    if (seg.y > seg.x && seg.y >= p.remaining) {
      ended(p);  // the surface the camera sees
      return kEnded;
    }
    return kLeaves;
  }
  if (p.bounce == uint(vol.counts.x)) {
    ended(p);
    return kEnded;
  }
  vec3 x = p.pos + t * p.dir;
  // Collision estimator: emission where the medium absorbs, then the scattered share.
  depositAt(vec4(p.weight * (1.0 - vol.albedo.rgb) * vol.emission.rgb, 0.0));
  p.weight *= vol.albedo.rgb;
  float phase = henyeyGreenstein(dot(p.dir, frame.sunDirection.xyz), vol.albedo.w);
  vec3 sun = p.weight * frame.sunIrradiance.rgb * phase * surfaceShadow(x);
  if (any(greaterThan(abs(sun), vec3(0.0)))) {
    shadow = Path(x, kNoCollision, frame.sunDirection.xyz, sun, p.pixel, p.sampleIndex, kShadow,
                  p.bounce, 0u, p.hops);
    hasShadow = true;
    ++launchedBy[kShadow];
  }
  ++p.bounce;
  if (p.bounce >= 3u) {
    float q = max(max(p.weight.r, p.weight.g), p.weight.b);
    if (next(rng) >= q) {
      p.draws = rng.index;
      ended(p);
      return kEnded;
    }
    p.weight /= q;
  }
  p.dir = sampleHenyeyGreenstein(p.dir, vol.albedo.w, next(rng), next(rng));
  p.draws = rng.index;
  p.pos = x;
  p.remaining = kNoCollision;
  return kGoesOn;
}

void main() {
  bool camera = kCameraJobs && job.x == 0;
  uint first, items;
  vec3 entry, dir;
  float remaining;
  uint index;
  if (camera) {
    // A pixel's camera samples limits.x + [z·limits.w, (z + 1)·limits.w) of the batch's
    // batchSamples, the pixels in 8×8 tiles from row job.y on (job.z rows).
    ivec2 pixel = ivec2(gl_GlobalInvocationID.x, uint(job.y) + gl_GlobalInvocationID.y);
    if (pixel.x >= frame.imageSize.x || gl_GlobalInvocationID.y >= uint(job.z)) return;
    uint chunk = gl_GlobalInvocationID.z * uint(limits.w);
    if (chunk >= uint(batchSamples)) return;
    index = uint(pixel.y * frame.imageSize.x + pixel.x);
    float depth = texelFetch(viewDepth, pixel, 0).r;
    vec2 ndc = (vec2(pixel) + 0.5) / vec2(frame.imageSize.xy) * 2.0 - 1.0;
    vec3 viewRay = vec3(ndc * frame.cameraParams.xy, -1.0);
    vec3 eye = frame.inverseView[3].xyz;
    dir = normalize(mat3(frame.inverseView) * viewRay);
    float surface = depth > 0.0 ? depth * length(viewRay) : kNoCollision;
    // The ray's span in the whole volume; its owner is the brick where it enters.
    vec2 span = rayBoxSpan(eye, dir, wholeLo.xyz, wholeHi.xyz, 0.0, surface, false);
    float t0 = span.x, t1 = span.y;
    if (t1 <= t0) return;
    entry = eye + t0 * dir;
    if (brickAt(entry + wholeLo.w * dir) != job.w) return;
    remaining = surface < kNoCollision ? surface - t0 : kNoCollision;
    first = uint(limits.x) + chunk;
    items = min(uint(limits.w), uint(batchSamples) - chunk);
  } else {
    // Incoming paths: limits.w consecutive ones an invocation (8-row columns of invocations),
    // up to the chunk's end limits.x.
    uint invocation = gl_GlobalInvocationID.y * 8u + gl_GlobalInvocationID.x;
    if (invocation >= uint(job.z)) return;
    first = uint(job.y) + invocation * uint(limits.w);
    items = min(uint(limits.w), uint(limits.x) - min(first, uint(limits.x)));
  }
  // Each estimator and the sampler has one call site (llvmpipe inlines every call and runs
  // both sides of a divergent branch, so a loop holds only what each iteration needs): the
  // camera's segment first, then the path's free paths, each collision's shadow ray traced
  // through the brick at once.
  // One loop for all the invocation's items: a lane whose item has ended takes its next one at
  // once, so the lanes of a vector wait for the longest chain of items, not for each item's
  // longest path (as volume.comp's batch of samples).
  uint i = 0u;
  bool fresh = true;  // the item in hand is to be set up
  Path path, ray, whole, segment;
  bool hasPath = false, hasShadow = false, segmentOut = false, waits = false;
  float segmentT = 0.0;
  Rng rng;
  for (int guard = 0; guard < 1 << 30 && i < items; ++guard) {
    ++nLoop;
    if (fresh) {
      fresh = false;
      outputs = 0u;
      bool hasSegment;
      if (camera) {
        // The camera ray is the same at every sample of the pixel: as in tile mode
        // (volume.comp), samples i·e (e = vol.samples.y) trace its segment, each for the e
        // samples from there (fewer at the end), whose count it carries in weight.z.
        uint s = first + i;
        path = Path(entry, remaining, dir, vec3(1.0), index, s, kCamera, 0u, 0u, 0u);
        ray = path;
        ray.kind = kTransmittance;
        ray.weight = vec3(1.0, 0.0, float(min(uint(vol.samples.y), uint(vol.samples.x) - s)));
        hasPath = true;
        hasSegment = s % uint(vol.samples.y) == 0u;
        hasShadow = false;
        ++launchedBy[kCamera];
        if (hasSegment) ++launchedBy[kTransmittance];
        // The sample as one record: its path, with its segment (T = 1, no draws yet) if it has
        // one, at the entry.
        whole = path;
        if (hasSegment) {
          whole.kind = kCameraAndSegment;
          whole.weight = ray.weight;
        }
      } else {
        Path p = unpackPath(first + i);
        whole = p;
        if (p.hops >= 2u) ++nDeep;
        bool both = p.kind == kCameraAndSegment;
        hasPath = kTracesPaths && (p.kind == kCamera || both);
        hasSegment = kTracesSegments && (p.kind == kTransmittance || both);
        hasShadow = kTracesShadows && p.kind == kShadow;
        path = p;
        ray = p;
        if (both) {
          path.kind = kCamera;
          path.weight = vec3(1.0);
          ray.kind = kTransmittance;
          ray.weight = vec3(p.weight.x, 0.0, p.weight.z);
          ray.draws = uint(p.weight.y);
        }
      }
      // The segment, traced first; if it leaves the brick, it goes with the path's first step's
      // output: together as one kind-3 path if the path leaves too, else alone (the step's
      // shadow ray waits for the next iteration). An iteration traces a step of the path or its
      // shadow ray and ends with at most one leave (a path that leaves sent no shadow ray). An
      // item not begun within the loop budget waits whole for this rank's next round (one
      // output, nothing traced).
      waits = !loopBudgetLeft();
      if (waits) hasPath = hasSegment = hasShadow = false;
      segment = ray;
      segmentT = 0.0;
      segmentOut = false;
      if (kTracesSegments && hasSegment)
        segmentOut = traceTransmittance(segment, segmentT) == kLeaves;
      rng = streamOf(path);
    }
    if (hasPath || hasShadow || segmentOut || waits) {
      Path leaving = waits ? whole : path;
      float outT = 0.0;
      bool hasOut = waits, suspend = waits;
      waits = false;
      // (With the segment out, a step that could be suspended, or a counter the float cannot
      // carry, waits: the two then leave apart.)
      bool together = !segmentOut || (outputs < uint(limits.z) && loopBudgetLeft() &&
                                      segment.draws < 16777216u);
      if (kTracesPaths && hasPath && !hasShadow && together) {
        int status = stepPath(path, rng, ray, hasShadow, outT);
        hasPath = status == kGoesOn;
        hasOut = status >= kLeaves;
        suspend = status == kSuspend;
        leaving = path;
      }
      if (kTracesShadows && hasShadow && !segmentOut) {
        // Past the loop budget the shadow ray is suspended as it stands.
        suspend = !loopBudgetLeft();
        hasOut = suspend || traceShadow(ray, outT) == kLeaves;
        if (hasOut) leaving = ray;
        hasShadow = false;
      }
      if (segmentOut) {
        if (hasOut) {
          leaving.kind = kCameraAndSegment;
          leaving.weight = vec3(segment.weight.x, float(segment.draws), segment.weight.z);
        } else {
          leaving = segment;
          outT = segmentT;
          hasOut = true;
        }
        segmentOut = false;
      }
      if (hasOut) leave(leaving, outT, suspend);
    }
    if (!(hasPath || hasShadow || segmentOut || waits)) {
      endItem(path.pixel);
      ++i;
      fresh = true;
    }
  }
  if (loopLimitReached()) atomicAdd(forwardCount[13], 1u);
  flushAll();
}
