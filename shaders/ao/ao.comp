#version 450 core
// Screen-space obscurance O of each pixel of a region (GL window coordinates), one method chosen
// by AO_METHOD (node/passes/ao_params.hpp):
//  1 uniform, 2 importance (thesis 2.1): containment tests of points x + rω within R, marched
//    outwards along each direction ω (ao.steps);
//  3 vao: line samples through a sphere centred on x (volumetric obscurance, the classic);
//  4 vao-slope (thesis 2.2): line samples through the tangent sphere, centre x + R·n;
//  5 gtao: horizon search in slices (Jimenez et al. 2016).
// Each sample reads one texel of depth and one of normal (texelFetch; surfaceDepth()).
#include "common/frame.glsl"
#include "common/ao_params.glsl"
#include "common/basis.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D viewDepth;
layout(binding = 1) uniform sampler2D worldNormal;
layout(binding = 2) uniform sampler2D viewDepthBack;  // second layer (ao.layers.x), 0: none
layout(binding = 0, r32f) uniform writeonly image2D outAo;  // full frame, window coordinates

layout(location = 0) uniform ivec4 region;  // origin and size, window coordinates

ivec2 p0 = ivec2(0);     // this pixel
float maxPixels = 0.0;  // reach limit (the halo every rank has)
float bias = 0.0;       // containment tolerance, world units

// Whether a sample at window position w may be read: inside the image and within the reach
// limit. Samples that may not count as free (nothing known to occlude them).
bool readable(vec2 w, out ivec2 texel) {
  texel = ivec2(floor(w));
  if (any(lessThan(texel, ivec2(0))) || any(greaterThanEqual(texel, frame.imageSize.xy)))
    return false;
  return all(lessThanEqual(abs(texel - p0), ivec2(int(maxPixels))));
}

vec3 viewNormal(ivec2 texel) {
  return normalize(mat3(frame.view) * texelFetch(worldNormal, texel, 0).xyz);
}

float radius = 1.0;  // R as used for this pixel

// The view-space ray through window position w, scaled so that its point at parameter t has view
// depth t.
vec3 rayThrough(vec2 w) {
  vec2 ndc = w / vec2(frame.imageSize.xy) * 2.0 - 1.0;
  return vec3(ndc * frame.cameraParams.xy, -1.0);
}

// The view depth of the surface seen at window position w, read from texel t (depth d): the
// texel's depth and normal give its tangent plane, met by the ray through w itself rather than
// through the texel's centre. Without it, a sample within a texel's footprint of a plane is
// compared with the plane's depth half a texel away, and an open plane reads as occluded at
// grazing angles. Two fetches (depth, normal) per sample. Kept within 25 % of d, where the
// tangent plane would be extrapolated across a silhouette.
// Where the ray through window position w meets the plane of normal m through o (view space), in
// view depth; false where the ray runs along the plane or meets it behind the eye. `denominator`:
// m · the ray (per unit of view depth).
bool planeDepth(vec2 w, vec3 m, vec3 o, out float depth, out float denominator) {
  denominator = dot(m, rayThrough(w));
  depth = abs(denominator) < 1e-4 ? 0.0 : dot(m, o) / denominator;
  return depth > 0.0;
}

bool planeDepth(vec2 w, vec3 m, vec3 o, out float depth) {
  float denominator;
  return planeDepth(w, m, o, depth, denominator);
}

float surfaceDepth(vec2 w, vec3 m, vec3 o, float d, out float slope) {
  float at, denominator;
  bool meets = planeDepth(w, m, o, at, denominator);
  // How fast the ray goes behind the tangent plane, along its normal, per unit of view depth.
  slope = max(-denominator, 1e-4);
  return meets ? clamp(at, 0.75 * d, 1.25 * d) : d;
}

float surfaceDepth(vec2 w, ivec2 t, float d, out float slope) {
  return surfaceDepth(w, viewNormal(t), viewPosition(t, d), d, slope);
}

float surfaceDepth(vec2 w, ivec2 t, float d) {
  float slope;
  return surfaceDepth(w, t, d, slope);
}

// Where, along the ray through window position w, the solid whose surface texel t shows (met at
// view depth `front`) ends, in view depth — the containment tests' thickness.
//  - One layer: the depth buffer says nothing of what lies behind a surface, and taking all of it
//    as solid darkens everything behind a foreground object: surfaces are taken to be at most R
//    thick along the view axis (a range check, as XeGTAO's) — a thickness that depends on the
//    view angle, too thin where a floor is seen at a grazing angle.
//  - Two layers: where the second layer shows a surface seen from behind at that texel, the solid
//    ends there — the object's own extent, whatever the view — or where the next surface seen
//    from the front begins, if that is nearer. Where it shows none, or the first layer is itself
//    seen from behind: a surface with a next surface behind it is a sheet (a one-sided
//    card over a floor: nothing to tell its thickness, and air behind it down to the next
//    surface); one with nothing behind it (an open floor, a wall) is R thick along its normal —
//    `slope` converts that to view depth — not along the view axis.
// `next`: the texel's next surface beyond `front` (0: none, or one layer); `nextEnd`: where the
// solid it begins ends — the second layer's first surface seen from behind beyond it, or, where
// there is none (an open floor or wall behind a foreground object), R behind it along the view
// axis (its normal is not stored).
float solidEnd(ivec2 t, float front, float slope, out float next, out float nextEnd) {
  next = 0.0;
  nextEnd = 0.0;
  if (ao.layers.x == 0) return front + radius;
  vec3 layers = texelFetch(viewDepthBack, t, 0).rgb;
  float back = layers.x;
  next = layers.y > front ? layers.y : 0.0;
  nextEnd = layers.z > next ? layers.z : next + radius;
  if (back > front) return next > 0.0 ? min(back, next) : back;
  if (next > 0.0) return front + bias;
  return front + radius / slope;
}

// Thesis 2.1's containment test of view-space point q against the solid the depth buffer shows:
// kInFront — in front of the surface it projects onto (within the bias), or nothing known there;
// kInside — within that surface's solid or, with two layers, within the next solid (solidEnd);
// kBehind — behind the solid and outside the next. The surface starts at the texel's tangent
// plane met by the sample's ray (surfaceDepth) where that lies behind the texel's own depth, and
// at the texel's depth where the plane comes nearer: a plane is then open on both halves of its
// texel, and the tangent plane of a convex surface near its silhouette (outside the surface, and
// nearer than it off the texel's centre) does not take points just outside the surface for points
// within it (terrain at 0.5R: such pixels read 0.45 where the truth is 1, the march blocking the
// rest of their direction). The texel's tangent plane (normal `m` through `o`, view space) and
// where the sample's ray meets it (`front`) are given back for the march.
const int kInFront = 0, kInside = 1, kBehind = 2;
int containment(vec3 q, out vec3 m, out vec3 o, out float front) {
  m = vec3(0.0);
  o = vec3(0.0);
  front = 0.0;
  if (q.z >= 0.0) return kInFront;
  ivec2 t;
  vec2 w = projectToWindow(q);
  if (!readable(w, t)) return kInFront;
  float d = texelFetch(viewDepth, t, 0).r;
  if (d <= 0.0) return kInFront;
  m = viewNormal(t);
  o = viewPosition(t, d);
  float slope;
  front = surfaceDepth(w, m, o, d, slope);
  float seen = max(front, d);
  float z = -q.z;
  if (z <= seen + bias) return kInFront;
  float next, nextEnd;
  if (z <= solidEnd(t, seen, slope, next, nextEnd)) return kInside;
  return next <= 0.0 || z <= next + bias || z > nextEnd ? kBehind : kInside;
}

// The same for the line through view-space (xy, ·) parallel to the view axis: its view depth
// where it meets the tangent plane of texel t.
float surfaceDepthOnAxisLine(vec2 xy, ivec2 t, float d) {
  vec3 m = viewNormal(t);
  if (abs(m.z) < 1e-4) return d;
  vec3 o = viewPosition(t, d);
  float z = o.z - (m.x * (xy.x - o.x) + m.y * (xy.y - o.y)) / m.z;
  return clamp(-z, 0.75 * d, 1.25 * d);
}

#if AO_METHOD == 5
// GTAO's slice: the angle from v of a side's horizon of cosine hc (side 0 towards +dir, positive;
// side 1 negative), clamped to the hemisphere around the projected normal at angle n.
float gtaoHorizon(int side, float hc, float n) {
  const float kPi2 = 1.57079632679;
  return side == 0 ? n + min(acos(hc) - n, kPi2) : n + max(-acos(hc) - n, -kPi2);
}
// The slice's cosine-weighted arc between v and angle h (either side).
float gtaoArc(float h, float n, float cosN, float sinN) {
  return (cosN + 2.0 * h * sinN - cos(2.0 * h - n)) * 0.25;
}
#endif

float obscurance(vec3 x, vec3 n, float R, vec2 rj) {
  const float kTwoPi = 6.28318530718;
  int N = ao.counts.x;
  float rot = rj.x, jit = rj.y;
#if AO_METHOD == 1 || AO_METHOD == 2
  // D directions, K distances along each (AoSettings::marchSteps: ao.steps, at most N/4),
  // stratified; the last direction takes what is left of N. Along a direction the tests go
  // outwards and the first occluded one blocks the rest (and is the last fetched): the estimand is
  // then the ray's first hit, as O_ref's, rather than each point's containment alone (a point
  // beyond a solid thinner than R is free, the ray to it is not). K = 1: every test its own
  // direction, nothing marched.
  mat3 tbn = frameAround(n);
  float p = ao.shape.y;
  int K = max(ao.layers.y, 1);
  int D = (N + K - 1) / K;
  float freeSum = 0.0, weightSum = 0.0;
  for (int g = 0; g < D; ++g) {
    int k = min(K, N - g * K);
    float u1 = (float(g) + jit) / float(D);
    float u2 = fract(float(g) * 0.7548776662 + rot);
    float u3 = fract(float(g) * 0.5698402910 + rot + jit);
#if AO_METHOD == 2
    // Cosine-distributed direction, distances by μ' (r = R·u^(1/p)): every test weighs the same.
    float s = sqrt(u1);
    vec3 w = vec3(s * cos(kTwoPi * u2), s * sin(kTwoPi * u2), sqrt(max(1.0 - u1, 0.0)));
#else
    // Uniform direction (cos θ = u1) and distance (r = R·u): weight (cos θ/π)·μ'(r) / pdf
    // = 2p·cos θ·(r/R)^(p−1), normalised by the weights' sum.
    float c = u1, s = sqrt(max(1.0 - c * c, 0.0));
    vec3 w = vec3(s * cos(kTwoPi * u2), s * sin(kTwoPi * u2), c);
#endif
    vec3 dir = tbn * w;
    bool blocked = false;
    // The previous test's state and surface: a test behind a solid after one in front of it, or
    // in front after one behind, both on one plane, means the segment between them went through
    // the solid (a slab thinner than the steps), and blocks the direction as a test inside would.
    int stateBefore = kInside;
    float frontBefore = 0.0;
    vec3 qBefore = vec3(0.0);
    for (int j = 0; j < k; ++j) {
      float u = (float(j) + u3) / float(k);
#if AO_METHOD == 2
      float r = R * pow(max(u, 1e-7), 1.0 / p);
      float weight = 1.0 / float(k);
#else
      float r = R * max(u, 1e-7);
      float weight = 2.0 * p * c * pow(r / R, p - 1.0) / float(k);
#endif
      weightSum += weight;
      if (!blocked) {
        vec3 q = x + r * dir, m, o;
        float front;
        int state = containment(q, m, o, front);
        if (state == kInside) blocked = true;
        bool across = (state == kInFront && stateBefore == kBehind) ||
                      (state == kBehind && stateBefore == kInFront);
        if (across && front > 0.0 && frontBefore > 0.0) {
          // This test's tangent plane met by the previous test's ray, against the previous
          // test's own surface there: one surface (within the bias and 1 % of the depth), not a
          // silhouette between two.
          float plane;
          blocked = planeDepth(projectToWindow(qBefore), m, o, plane) &&
                    abs(plane - frontBefore) <= bias + 0.01 * frontBefore;
        }
        stateBefore = state;
        frontBefore = front;
        qBefore = q;
      }
      if (!blocked) freeSum += weight;
    }
  }
  return weightSum > 0.0 ? freeSum / weightSum : 1.0;
#elif AO_METHOD == 3 || AO_METHOD == 4
  // Line samples through a sphere of radius R, through points uniform over the disk across the
  // view axis; the part of a line's chord in front of the depth buffer is free.
#if AO_METHOD == 3
  // Volumetric obscurance (Loos & Sloan 2010), the classic integration: the sphere is centred on
  // x and knows nothing of the surface's slope; a plane through x leaves half of it free, hence
  // O = min(1, 2·free/total). Lines come in antipodal pairs, so any plane gives exactly 1.
  vec3 centre = x;
#else
  // Thesis 2.2: the tangent sphere, centre x + R·n — the integration follows the local slope of
  // the surface, so a plane leaves the whole sphere free and O = free/total needs no rescaling.
  // Each line is its pixel's ray: a ray through a disk point stands for the solid angle
  // dA·cos³/z² and its volume element is r² dr, so with t the view depth along the ray
  // (r = t/cos) the chord [t₀, t₁] holds volume ∝ t₁³ − t₀³ — the depth buffer's perspective,
  // exactly.
  vec3 centre = x + R * n;
#endif
  float freeSum = 0.0, chordSum = 0.0;
  for (int i = 0; i < N; ++i) {
    int pair = i / 2;
    float u1 = (float(pair) + jit) / float((N + 1) / 2);
    float u2 = fract(float(pair) * 0.7548776662 + rot);
    float rho = R * sqrt(u1);
    float sgn = (i % 2 == 0) ? 1.0 : -1.0;
    // An odd N ends with the centre line, which any plane through x splits in half.
    if (i == N - 1 && N % 2 == 1) rho = 0.0;
    vec3 q = centre + sgn * vec3(rho * cos(kTwoPi * u2), rho * sin(kTwoPi * u2), 0.0);
    vec2 w = projectToWindow(q);
    ivec2 t;
    float d = 0.0;
    if (q.z < 0.0 && readable(w, t)) d = texelFetch(viewDepth, t, 0).r;
#if AO_METHOD == 3
    // Lines parallel to the view axis, as Loos & Sloan: the chord at depth(centre) ± h, of
    // uniform weight 2h (the lines are parallel). The occluder seen at w, taken as its tangent
    // plane, is met by the line itself.
    float h = sqrt(max(R * R - rho * rho, 0.0));
    float front = -q.z - h, L = 2.0 * h;
    if (d > 0.0) d = surfaceDepthOnAxisLine(q.xy, t, d);
    chordSum += L;
    freeSum += d <= 0.0 ? L : clamp(d + bias - front, 0.0, L);
#else
    // The line is the pixel's own ray (the one the depth buffer measures along) through the
    // sphere, between the ray's two crossings, in view depth.
    vec3 dir = rayThrough(w);
    float a = dot(dir, dir), b = dot(dir, centre);
    float disc = b * b - a * (dot(centre, centre) - R * R);
    float halfChord = sqrt(max(disc, 0.0)) / a;
    float front = b / a - halfChord, back = b / a + halfChord;
    float cubeFront = front * front * front, L = back * back * back - cubeFront;
    chordSum += L;
    if (d <= 0.0) {
      freeSum += L;
      continue;
    }
    float slope;
    d = surfaceDepth(w, t, d, slope);
    // The solid the texel shows, as the containment test's (solidEnd). With one layer, a chord
    // that starts within R behind the surface is occluded to its end, one that starts further
    // behind is free.
    float next, nextEnd;  // the chords count the first solid alone
    float end = solidEnd(t, d, slope, next, nextEnd);
    if (ao.layers.x == 0) end = front - d > R ? d : 1e30;
    // Free: the chord in front of the solid and behind it.
    float solid0 = clamp(d + bias, front, back), solid1 = clamp(end, solid0, back);
    freeSum += (solid0 * solid0 * solid0 - cubeFront) +
               (back * back * back - solid1 * solid1 * solid1);
#endif
  }
  float fraction = chordSum > 0.0 ? freeSum / chordSum : 1.0;
#if AO_METHOD == 3
  return min(1.0, 2.0 * fraction);
#else
  return fraction;
#endif
#elif AO_METHOD == 5
  // GTAO: S slices of T steps each way; per slice the cosine-weighted arc between the two
  // horizons, clamped to the hemisphere around the normal projected into the slice. A slice's
  // unoccluded arc is |n_proj|·(cos n + n·sin n), which is 1 only on average over slice directions
  // (Jimenez et al. divide by nothing and a tilted open plane reads a few % off per pixel): the
  // estimate here is the ratio of the visible to the unoccluded sum over the slices, exactly 1
  // where nothing rises above the tangent plane and consistent as S grows. The estimand is O_ref's,
  // the fuzzy measure of the first hit: the steps go outwards, and a sample that raises its side's
  // horizon is the first surface met by the directions between the old horizon and the new, so
  // that band of the arc counts μ(d) of the sample's distance d (the depth buffer taken as a height
  // field); above the last horizon μ is 1. With μ a step at R this is the binary visibility.
  const float kPi2 = 1.57079632679;
  ivec2 split = gtaoSplit(N);
  int S = split.x, T = split.y;
  vec3 v = normalize(-x);
  float rpx = R * pixelsPerUnit(-x.z);
  float visibility = 0.0, unoccluded = 0.0;
  for (int s = 0; s < S; ++s) {
    float phi = 3.14159265359 * (float(s) + rot) / float(S);
    vec3 dir = vec3(cos(phi), sin(phi), 0.0);
    vec3 ortho = dir - dot(dir, v) * v;
    vec3 axis = normalize(cross(ortho, v));
    vec3 pn = n - axis * dot(n, axis);
    float pnLength = length(pn);
    if (pnLength < 1e-6) continue;
    float cosN = clamp(dot(pn, v) / pnLength, -1.0, 1.0);
    float angN = sign(dot(ortho, pn)) * acos(cosN);
    float sinN = sin(angN);
    // Each side's horizon (the cosine to v: +dir side, −dir side), from the tangent plane up, and
    // the arc its rises have covered, weighted by μ of the surface that raised it.
    vec2 hcos = vec2(cos(angN + kPi2), cos(angN - kPi2));
    vec2 covered = vec2(0.0);
    for (int j = 0; j < T; ++j) {
      float step = max(rpx * (float(j) + jit) / float(T), 1.0);
      for (int side = 0; side < 2; ++side) {
        vec2 w = vec2(p0) + 0.5 + (side == 0 ? 1.0 : -1.0) * dir.xy * step;
        ivec2 t;
        if (!readable(w, t)) continue;
        float d = texelFetch(viewDepth, t, 0).r;
        if (d <= 0.0) continue;
        // The surface at w itself, on the slice (not at the texel's centre, off it).
        vec3 delta = rayThrough(w) * surfaceDepth(w, t, d) - x;
        float dist = length(delta);
        // Beyond R the first hit is free (μ = 1): it raises nothing.
        if (dist < 1e-6 * R || dist > R) continue;
        float hc = dot(delta / dist, v);
        float old = side == 0 ? hcos.x : hcos.y;
        if (hc <= old) continue;
        float band = gtaoArc(gtaoHorizon(side, old, angN), angN, cosN, sinN) -
                     gtaoArc(gtaoHorizon(side, hc, angN), angN, cosN, sinN);
        if (side == 0) {
          hcos.x = hc;
          covered.x += fuzzyMeasure(dist) * band;
        } else {
          hcos.y = hc;
          covered.y += fuzzyMeasure(dist) * band;
        }
      }
    }
    float open = gtaoArc(gtaoHorizon(0, hcos.x, angN), angN, cosN, sinN) +
                 gtaoArc(gtaoHorizon(1, hcos.y, angN), angN, cosN, sinN);
    visibility += pnLength * (open + covered.x + covered.y);
    unoccluded += pnLength * (cosN + angN * sinN);
  }
  return unoccluded > 0.0 ? visibility / unoccluded : 1.0;
#else
  return 1.0;
#endif
}

void main() {
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(local, region.zw))) return;
  p0 = region.xy + local;
  float d = texelFetch(viewDepth, p0, 0).r;
  float O = 1.0;
  if (d > 0.0) {
    vec3 x = viewPosition(p0, d);
    vec3 n = viewNormal(p0);
    maxPixels = ao.shape.w;
#if AO_METHOD == 1 || AO_METHOD == 2
    // The containment tests keep R and its μ: a test beyond the reach limit reads nothing and is
    // free, and a direction blocked before it stays blocked (the march). Shortening R would
    // rescale μ and open every hit.
    float R = ao.shape.x;
#else
    // R shortened where it would project beyond the reach limit: the line samples' sphere and
    // GTAO's steps are laid out across R.
    float R = min(ao.shape.x, maxPixels / pixelsPerUnit(d));
#endif
    bias = ao.shape.z * R;
    radius = R;
    x += n * (1e-4 * d);  // off the surface by the depth buffer's own precision
    O = clamp(obscurance(x, n, R, interleaveOffsets(p0)), 0.0, 1.0);
  }
  imageStore(outAo, p0, vec4(O));
}
