// Free-path sampling and transmittance in the traced box (needs volume_params.glsl, random.glsl
// and loop_budget.glsl: every loop ticks nLoop),
// by VOLUME_SAMPLER:
//  1 raymarch: fixed steps of vol.emission.w, the density at a jittered point of each (biased);
//  2 woodcock (thesis 3.1): delta tracking against the box's global majorant σ̄; tentative
//    collisions with probability 1 − σ/σ̄ are virtual and change nothing;
//  3 majorant-grid (thesis 3.2): a 3D DDA over the majorant cells finds the cell in which the
//    sampled optical depth −ln u of the piecewise-constant majorant is reached; Woodcock runs only
//    inside that cell, against its own majorant, and a rejected collision draws a fresh optical
//    depth from there (the exponential is memoryless). With MAJORANT_RUNS, a cell whose
//    neighbours up to reach − 1 cells away have nearly its majorant (empty space, uniform haze)
//    is crossed with that whole cube in one step, under the cube's largest majorant, the DDA
//    restarting where the ray leaves it. A tentative collision whose uniform u·σ̄_cell falls below
//    the cell's lower bound of σ is real without a look-up (decomposition tracking, Kutz et al.
//    2017, with the bound as the control: the same outcome as the look-up would give).
// Transmittance by CAMERA_TRANSMITTANCE (camera rays) and SHADOW_TRANSMITTANCE (next-event
// estimation), each: 1 ratio tracking against the sampler's majorants; 2 residual ratio tracking on the control grid
// (node/scene/control_grid.hpp): exp(−∫σ_c) exactly along a DDA over the control cells, times
// ratio tracking of σ − σ_c at the rate k·r of each cell's residual bound r; 3 unbiased
// raymarching on the control grid (after Kettunen et al. 2021): X = a jittered lattice quadrature
// of σ (step vol.emission.w), looked up only in control cells where σ is not constant — an
// unbiased estimate of τ — and exp(−τ) by the power series about a pivot X₀:
// exp(−X₀)·Σ_k Π_{j≤k} (X₀ − X_j)/j over independent estimates X_j, the first term always taken
// and later ones by Russian roulette; 4 the track-length estimator: 1 if a free path sampled by
// delta tracking leaves the segment, else 0. The raymarch sampler sums its quadrature for both.
const float kNoCollision = 1e30;

#if VOLUME_SAMPLER == 3 || CONTROL_GRID
struct Dda {
  ivec3 cell;
  ivec3 stepDir;
  vec3 tMax;    // ray parameter where the ray leaves the cell across each axis
  vec3 tDelta;  // parameter across one cell along each axis
  vec3 invQd;   // 1 / the ray's direction in texels (0 along an axis it does not move on)
  ivec3 cells;  // the grid's cells along each axis
  float size;   // its cell edge (texels)
};

// The DDA's cell at t and where the ray leaves it across each axis.
void ddaPlace(inout Dda g, vec3 o, vec3 d, float t) {
  vec3 q = toTexel(o + t * d);
  g.cell = clamp(ivec3(floor(q / g.size)), ivec3(0), g.cells - 1);
  vec3 boundary = (vec3(g.cell) + vec3(greaterThan(g.stepDir, ivec3(0)))) * g.size;
  g.tMax = mix(t + (boundary - q) * g.invQd, vec3(kNoCollision), equal(g.stepDir, ivec3(0)));
}

Dda ddaStart(vec3 o, vec3 d, float t, float s, ivec3 cells) {
  vec3 qd = d * vol.worldToTexel.w;
  bvec3 still = lessThan(abs(qd), vec3(1e-12));
  Dda g;
  g.cells = cells;
  g.size = s;
  g.stepDir = mix(ivec3(sign(qd)), ivec3(0), still);
  g.invQd = mix(1.0 / qd, vec3(0.0), still);
  g.tDelta = mix(s * abs(g.invQd), vec3(kNoCollision), still);
  ddaPlace(g, o, d, t);
  return g;
}

// Steps into the next cell; false once the ray leaves the grid. Branchless: the axis of the
// nearest crossing as a mask (no dynamic indexing of vector components).
bool ddaAdvance(inout Dda g) {
  bvec3 axis = lessThanEqual(g.tMax, min(g.tMax.yzx, g.tMax.zxy));
  axis = bvec3(axis.x, axis.y && !axis.x, axis.z && !axis.x && !axis.y);  // one axis on ties
  g.cell += ivec3(axis) * g.stepDir;
  g.tMax += vec3(axis) * g.tDelta;
  ++nDda;
  return all(greaterThanEqual(g.cell, ivec3(0))) && all(lessThan(g.cell, g.cells));
}

// The span the DDA's cell starts at t: over [t, tEnd) — the cell's exit, or the exit of the cube
// of its run (reach − 1 cells each way) where that lies beyond t (not so only if the cells are
// below float resolution at t) — an upper value m and a lower value lo: the σ_t majorant and lower
// bound (majorant grid), or the residual bound and the control (control grid).
struct Span {
  float m, lo, tEnd;
  bool jumps;  // the span ends beyond the cell: restart the DDA there
};

Span spanOf(Dda g, float t, float m, float lo, float reach) {
  Span s = Span(m, lo, min(min(g.tMax.x, g.tMax.y), g.tMax.z), false);
  if (reach > 1.0) {
    vec3 exits = g.tMax + (reach - 1.0) * g.tDelta;
    float cube = min(min(exits.x, exits.y), exits.z);
    s.jumps = cube > t;
    if (s.jumps) s.tEnd = cube;
  }
  return s;
}

// Past the span ending at t: false once the ray leaves the grid.
bool ddaNext(inout Dda g, Span span, vec3 o, vec3 d, float t) {
  if (!span.jumps) return ddaAdvance(g);
  ++nDda;
  ddaPlace(g, o, d, t);
  return true;  // t < t1 lies inside the traced box, so inside the grid
}
#endif

#if VOLUME_SAMPLER == 3
Dda majorantDda(vec3 o, vec3 d, float t) {
  return ddaStart(o, d, t, vol.texels.w, vol.cells.xyz);
}
Span majorantSpan(Dda g, float t) {
  vec3 c = cellMajorant(g.cell);
  return spanOf(g, t, c.x, c.z, c.y);
}

// The next tentative collision of the grid's majorant process along o + t·d, the optical depth
// `tau` of the majorant past t: t moves to it, or false once the ray reaches t1 or leaves the
// grid. The spans crossed on the way have a loop of their own: on SIMD hardware a DDA step then
// costs no look-up, and a tentative collision no DDA step.
bool tentativeCollision(inout Dda g, inout Span span, vec3 o, vec3 d, float t1, inout float t,
                        float tau) {
  float tExit = min(span.tEnd, t1);
  float segment = span.m * max(tExit - t, 0.0);
  while (tau >= segment) {
    ++nLoop;
    tau -= segment;
    t = max(t, tExit);
    if (t >= t1 || !ddaNext(g, span, o, d, t)) return false;
    span = majorantSpan(g, t);
    tExit = min(span.tEnd, t1);
    segment = span.m * max(tExit - t, 0.0);
  }
  t += tau / span.m;
  return true;
}
#endif

#if CONTROL_GRID
Dda controlDda(vec3 o, vec3 d, float t) {
  return ddaStart(o, d, t, vol.control.x, vol.controlCells.xyz);
}
Span controlSpan(Dda g, float t) {
  vec3 c = cellControl(g.cell);
  return spanOf(g, t, c.y, c.x, c.z);
}
#endif

#if VOLUME_SAMPLER == 2 || VOLUME_SAMPLER == 3
// Delta tracking over (t0, t1) from t0, the majorant's optical depth to the first tentative
// collision drawn already (tau).
float deltaTrackFrom(vec3 o, vec3 d, float t0, float t1, float tau, inout Rng rng) {
#if VOLUME_SAMPLER == 2
  float mbar = vol.boxHi.w, t = t0 + tau / mbar;
  for (;;) {
    ++nLoop;
    if (t >= t1) return kNoCollision;
    ++nTentative;
    if (next(rng) * mbar < extinctionAt(o + t * d)) return t;
    t -= log(1.0 - next(rng)) / mbar;
  }
#else
  Dda g = majorantDda(o, d, t0);
  ++nDda;
  Span span = majorantSpan(g, t0);
  float t = t0;
  for (;;) {
    ++nLoop;
    if (!tentativeCollision(g, span, o, d, t1, t, tau)) return kNoCollision;
    ++nTentative;
    float u = next(rng) * span.m;
    if (u < span.lo || u < extinctionAt(o + t * d)) return t;
    tau = -log(1.0 - next(rng));
  }
#endif
}

// The majorant's optical depth over (t0, t1): the box's σ̄ times the length, or the grid's spans
// along the walk delta tracking takes.
float majorantDepth(vec3 o, vec3 d, float t0, float t1) {
  if (t1 <= t0) return 0.0;
#if VOLUME_SAMPLER == 2
  return vol.boxHi.w * (t1 - t0);
#else
  Dda g = majorantDda(o, d, t0);
  ++nDda;
  Span span = majorantSpan(g, t0);
  float t = t0, depth = 0.0;
  for (;;) {
    ++nLoop;
    float tExit = min(span.tEnd, t1);
    depth += span.m * max(tExit - t, 0.0);
    t = max(t, tExit);
    if (t >= t1 || !ddaNext(g, span, o, d, t)) return depth;
    span = majorantSpan(g, t);
  }
#endif
}
#endif

// 1 − exp(−x) without cancellation for small x.
float oneMinusExp(float x) { return x < 1e-3 ? x * (1.0 - x * (0.5 - x / 6.0)) : 1.0 - exp(-x); }

// Distance t ∈ (t0, t1) of the first real collision along o + t·d, or kNoCollision.
float deltaTrack(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  if (t1 <= t0) return kNoCollision;
#if VOLUME_SAMPLER == 1
  float h = vol.emission.w, jitter = next(rng);
  float target = -log(1.0 - next(rng)), tau = 0.0;
  for (float t = t0; t < t1; t += h) {
    ++nLoop;
    float len = min(h, t1 - t);
    float sigma = extinctionAt(o + (t + jitter * len) * d);
    if (tau + sigma * len >= target) return t + (target - tau) / sigma;
    tau += sigma * len;
  }
  return kNoCollision;
#else
  if (VOLUME_SAMPLER == 2 && vol.boxHi.w <= 0.0) return kNoCollision;
  return deltaTrackFrom(o, d, t0, t1, -log(1.0 - next(rng)), rng);
#endif
}

// A path's free path (counted: paths, real collisions).
float freePath(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  ++nPaths;
  float t = deltaTrack(o, d, t0, t1, rng);
  if (t < kNoCollision) ++nReal;
  return t;
}

#if VOLUME_SAMPLER != 1
// A free path along a segment whose majorant optical depth M (majorantDepth) is known, forced to
// have at least one tentative collision in it: the first at optical depth −ln(1 − u·(1 − e^−M))
// of the majorant (the exponential conditioned to fall below M), delta tracking from there. The
// path stands for those with a tentative collision on the segment: the caller multiplies its
// throughput by their probability 1 − e^−M (oneMinusExp); those without one leave the segment
// unscattered, which must add nothing to the estimate. kNoCollision if M is 0; M = kNoCollision
// gives a plain free path. u ∈ [0, 1) is the uniform of the first draw (the caller's: a camera
// path's is stratified over the pixel's samples).
float forcedFreePath(vec3 o, vec3 d, float t0, float t1, float M, float u, inout Rng rng) {
  ++nPaths;
  if (M <= 0.0) return kNoCollision;
  float t = deltaTrackFrom(o, d, t0, t1, -log(1.0 - u * oneMinusExp(M)), rng);
  if (t < kNoCollision) ++nReal;
  return t;
}
#endif

// Russian roulette on a ratio-tracking estimate once it is small: unbiased, bounded work.
bool rouletteTransmittance(inout float T, inout Rng rng) {
  if (T >= 0.1) return true;
  if (next(rng) < 0.5) {
    T = 0.0;
    return false;
  }
  T *= 2.0;
  return true;
}

#if CONTROL_GRID && (CAMERA_TRANSMITTANCE == 3 || SHADOW_TRANSMITTANCE == 3)
// Two independent unbiased estimates of the optical depth of (t0, t1), one DDA walk over the
// control cells: on the lattice t0 + (i + u)·h of each jitter u, σ times h (a sum over a lattice
// with a uniform jitter is an unbiased estimate of an integral), σ read only in cells where it is
// not constant — in the others it is the cell's control, exactly.
vec2 opticalDepths(vec3 o, vec3 d, float t0, float t1, vec2 u) {
  float h = vol.emission.w;
  Dda g = controlDda(o, d, t0);
  ++nDda;
  Span span = controlSpan(g, t0);
  vec2 X = vec2(0.0);
  vec2 k = vec2(0.0);  // the next lattice point of each estimate
  for (;;) {
    ++nLoop;
    float tExit = min(span.tEnd, t1);
    if (span.m > 0.0) {
      // Both lattices' points in the span in order, one look-up each.
      vec2 s = t0 + (k + u) * h;
      for (float next = min(s.x, s.y); next < tExit; next = min(s.x, s.y)) {
        ++nLoop;
        float sigma = extinctionAt(o + next * d);
        bvec2 first = bvec2(s.x <= s.y, s.x > s.y);
        X += vec2(first) * sigma;
        k += vec2(first);
        s = t0 + (k + u) * h;
      }
    } else {
      // σ is the control all over the span: its points counted, not looked up (a point on the
      // span's end reads the same value on either side of it).
      vec2 end = max(k, ceil((tExit - t0) / h - u));
      X += (end - k) * span.lo;
      k = end;
    }
    if (tExit >= t1 || !ddaNext(g, span, o, d, tExit)) return X * h;
    span = controlSpan(g, tExit);
  }
}
#endif

#if VOLUME_SAMPLER == 1
// The raymarch's transmittance: exp of the jittered sum (biased).
float transmittanceRaymarch(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  float h = vol.emission.w, jitter = next(rng), tau = 0.0;
  for (float t = t0; t < t1; t += h) {
    ++nLoop;
    float len = min(h, t1 - t);
    tau += extinctionAt(o + (t + jitter * len) * d) * len;
  }
  return exp(-tau);
}
#endif

#if VOLUME_SAMPLER != 1 && (CAMERA_TRANSMITTANCE == 1 || SHADOW_TRANSMITTANCE == 1)
// Ratio tracking against the sampler's majorants.
float transmittanceRatio(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
#if VOLUME_SAMPLER == 2
  float mbar = vol.boxHi.w;
  if (mbar <= 0.0) return 1.0;
  float T = 1.0, t = t0;
  for (;;) {
    ++nLoop;
    t -= log(1.0 - next(rng)) / mbar;
    if (t >= t1) return T;
    T *= 1.0 - extinctionAt(o + t * d) / mbar;
    if (!rouletteTransmittance(T, rng)) return 0.0;
  }
#elif VOLUME_SAMPLER == 3
  Dda g = majorantDda(o, d, t0);
  ++nDda;
  Span span = majorantSpan(g, t0);
  float T = 1.0, t = t0, tau = -log(1.0 - next(rng));
  for (;;) {
    ++nLoop;
    if (!tentativeCollision(g, span, o, d, t1, t, tau)) return T;
    T *= 1.0 - extinctionAt(o + t * d) / span.m;
    if (!rouletteTransmittance(T, rng)) return 0.0;
    tau = -log(1.0 - next(rng));
  }
#endif
}
#endif

#if CONTROL_GRID && (CAMERA_TRANSMITTANCE == 2 || SHADOW_TRANSMITTANCE == 2)
// Residual ratio tracking on the control grid.
float transmittanceResidual(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  Dda g = controlDda(o, d, t0);
  ++nDda;
  Span span = controlSpan(g, t0);
  float T = 1.0, t = t0, k = vol.control.y;
  for (;;) {
    ++nLoop;
    float tExit = min(span.tEnd, t1);
    T *= exp(-span.lo * max(tExit - t, 0.0));
    float rate = k * span.m;
    if (rate > 0.0) {
      for (float s = t;;) {
        ++nLoop;
        s -= log(1.0 - next(rng)) / rate;
        if (s >= tExit) break;
        T *= 1.0 - (extinctionAt(o + s * d) - span.lo) / rate;
      }
    }
    if (!rouletteTransmittance(T, rng)) return 0.0;
    t = max(t, tExit);
    if (t >= t1 || !ddaNext(g, span, o, d, t)) return T;
    span = controlSpan(g, t);
  }
}
#endif

#if CONTROL_GRID && (CAMERA_TRANSMITTANCE == 3 || SHADOW_TRANSMITTANCE == 3)
// Unbiased raymarching on the control grid.
float transmittanceUnbiased(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  vec2 X = opticalDepths(o, d, t0, t1, vec2(next(rng), next(rng)));
  float term = X.x - X.y, sum = 1.0 + term;  // order 1, always taken
  for (int j = 2; j < 64; ++j) {
    ++nLoop;
    // Order j with probability q = min(1, |term|), its term divided by q: unbiased, and the
    // expected number of further orders is below Σ |term| (small where the estimates agree).
    // The bound of 63 orders truncates only a series whose terms Π (X₀ − X_i)/i stay ≥ 1 that
    // long, which needs estimates of τ dozens apart (not counted: a bias there, if ever met).
    float q = min(1.0, abs(term));
    if (q <= 0.0 || next(rng) >= q) break;
    float Xj = opticalDepths(o, d, t0, t1, vec2(next(rng), 0.5)).x;
    term *= (X.x - Xj) / (float(j) * q);
    sum += term;
  }
  return exp(-X.x) * sum;
}
#endif

#if VOLUME_SAMPLER != 1 && (CAMERA_TRANSMITTANCE == 4 || SHADOW_TRANSMITTANCE == 4)
// The track-length estimator: whether a free path sampled by the sampler (delta tracking, with
// decomposition on the grid) leaves the segment — E = P(no collision) = exp(−τ), stopping at the
// first real collision.
float transmittanceTrackLength(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  return deltaTrack(o, d, t0, t1, rng) >= kNoCollision ? 1.0 : 0.0;
}
#endif

// The estimator of each kind of ray: TransmittanceEstimator's value n names transmittanceBy<n>;
// the raymarch sampler sums its quadrature for both.
#define transmittanceBy1 transmittanceRatio
#define transmittanceBy2 transmittanceResidual
#define transmittanceBy3 transmittanceUnbiased
#define transmittanceBy4 transmittanceTrackLength
#define ESTIMATOR_NAMED(n) transmittanceBy##n
#define ESTIMATOR(n) ESTIMATOR_NAMED(n)
#if VOLUME_SAMPLER == 1
#define CAMERA_ESTIMATOR transmittanceRaymarch
#define SHADOW_ESTIMATOR transmittanceRaymarch
#else
#define CAMERA_ESTIMATOR ESTIMATOR(CAMERA_TRANSMITTANCE)
#define SHADOW_ESTIMATOR ESTIMATOR(SHADOW_TRANSMITTANCE)
#endif

// Along a camera ray (CAMERA_TRANSMITTANCE).
float transmittance(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  return t1 <= t0 ? 1.0 : CAMERA_ESTIMATOR(o, d, t0, t1, rng);
}

// Along a shadow ray of next-event estimation (SHADOW_TRANSMITTANCE).
float shadowTransmittance(vec3 o, vec3 d, float t0, float t1, inout Rng rng) {
  return t1 <= t0 ? 1.0 : SHADOW_ESTIMATOR(o, d, t0, t1, rng);
}
