// The scattering layers' marches: optical depth from a point on a surface to the box exit, or to
// the crossing of surface `to`, on a fixed integer grid of steps t_i = i · uStep from the start
// (as FirstHit marches), so that empty-space skipping can jump whole bricks and land on samples
// the plain march takes too. Needs volume.glsl and transfer.glsl; with NUM_SURFACES (the march
// to a surface) also surfaces.glsl and uIso.
//
// Skipping (SKIP_EMPTY): a brick is clear when the transfer function gives no extinction to any
// value in its range (uBrickExtinction, built from the volume's min–max bricks and the transfer
// function, nodes/extinction_bricks.h) and, for the march to `to`, when its range cannot hold
// that isovalue on the far side of the last sample. Skipping starts only from a sample without
// extinction; then every segment up to the brick's last sample adds an exact zero to the optical
// depth and no crossing, so jumping to that sample gives the same result bit for bit. llvmpipe
// guarantees it (tested); a GPU compiler that contracts or reorders the float arithmetic of the
// two loop bodies differently may not.
//
// A physical cut (CUT_SHAPES > 0 in a light ray's program) removes material: no extinction where
// it is removed, no arrival at `to` where `to` is removed, and bricks it wholly removes are
// clear. The cut face is not a surface for these marches: light reaches the inside through it.

uniform float uStep;  // world units
#ifdef NUM_SURFACES
uniform int uRefine;
uniform int uTo;
#endif

uint gMarchSamples = 0u;

// The extinction of the material at p, of value v: none where a cut removed it.
float sigmaAt(vec3 p, float v) {
#if CUT_SHAPES > 0
  if (cutRemovesMaterial(p, v)) return 0.0;
#endif
  return extinction(v);
}  // volume samples this invocation took, for the samples-per-ray report

#if SKIP_EMPTY
uniform sampler3D uBricks;           // RG: min, max value of each brick (common/empty_space.glsl)
uniform sampler3D uBrickExtinction;  // R: the largest extinction in the brick
uniform ivec3 uBrickDims;
const float kBrickMargin = 1.0 / 1024.0;  // texture filtering is not exactly convex

// The last step index whose sample stays in the brick of step i's sample; `clear` when that
// brick has no extinction and (with `iso` ≥ 0) cannot hold a crossing of it, seen from a
// sample of value prev. A march asks once per brick: the answer holds to the brick's last step.
int brickSpan(vec3 o, vec3 d, int i, float iso, float prev, out bool clear) {
  vec3 p = o + d * (float(i) * uStep);
  vec3 cell = toTexture(p) * vec3(uDims) / float(BRICK_SIZE);
  ivec3 b = clamp(ivec3(floor(cell)), ivec3(0), uBrickDims - 1);
  vec3 voxel = (uBoxMax - uBoxMin) / vec3(uDims);
  vec3 lo = uBoxMin + vec3(b * BRICK_SIZE) * voxel;
  vec3 hi = min(uBoxMin + vec3((b + 1) * BRICK_SIZE) * voxel, uBoxMax);
  clear = texelFetch(uBrickExtinction, b, 0).r == 0.0;
  bool removedTo = false;
#if CUT_SHAPES > 0
  // A ball a step beyond the brick that the cut wholly removes holds no extinction and, for
  // `to`, no crossing that counts.
  vec3 centre = 0.5 * (lo + hi);
  float reach = 0.5 * length(hi - lo) + uStep;
  clear = clear || cutDistanceAllMaterials(centre) < -reach;
#ifdef NUM_SURFACES
  removedTo = iso >= 0.0 && cutDistance(centre, uTo) < -reach;
#endif
#endif
  if (clear && iso >= 0.0 && !removedTo) {
    vec2 mm = texelFetch(uBricks, b, 0).rg;
    bool below = iso < mm.x - kBrickMargin && prev > iso;
    bool above = iso > mm.y + kBrickMargin && prev < iso;
    clear = below || above;
  }
  vec3 inv = 1.0 / d;
  vec3 tb = max((lo - o) * inv, (hi - o) * inv);
  float tExit = min(min(tb.x, tb.y), tb.z);
  return max(i, int(floor(tExit / uStep)));
}
#endif

// Optical depth from o along d to the box exit, through every surface; stops once nothing
// useful gets through (kOpaqueDepth).
float depthToExit(vec3 o, vec3 d) {
  float tn, tf;
  if (!intersectBox(o, d, tn, tf)) return 0.0;
  int steps = int(ceil(tf / uStep));
  float tau = 0.0;
  float prevSigma = sigmaAt(o, sampleVolume(o));
  float prevT = 0.0;
  ++gMarchSamples;
  int known = 0;  // steps up to here lie in a brick already found not clear
  for (int i = 1; i <= steps; ++i) {
#if SKIP_EMPTY
    // Only from a sample without extinction: the segment into the brick then adds zero too.
    int last = i;
    if (i > known && prevSigma == 0.0) {
      bool clear;
      int span = brickSpan(o, d, i, -1.0, 0.0, clear);
      if (clear) last = min(span, steps - 1); else known = span;
    }
    if (last > i) {
      i = last;
      prevT = min(float(i) * uStep, tf);
      prevSigma = sigmaAt(o + d * prevT, sampleVolume(o + d * prevT));
      ++gMarchSamples;
      continue;
    }
#endif
    float t = min(float(i) * uStep, tf);
    float sigma = sigmaAt(o + d * t, sampleVolume(o + d * t));
    ++gMarchSamples;
    tau += 0.5 * (prevSigma + sigma) * (t - prevT);
    prevSigma = sigma;
    prevT = t;
    if (tau > kOpaqueDepth) break;
  }
  return tau;
}

// March to the crossing of surface `to`; optical depth on the way. False when the ray leaves
// the volume first (tau then holds the depth to the exit) or becomes opaque.
// Marching starts on the surface `from` itself: only `to` is looked for, so the start is never
// mistaken for a crossing, and no path is skipped. (Only where there are surfaces: the light
// cache marches to the exit alone.)
#ifdef NUM_SURFACES
bool marchToSurface(vec3 o, vec3 d, out float tHit, out float tau) {
  tau = 0.0;
  tHit = -1.0;
  float tn, tf;
  if (!intersectBox(o, d, tn, tf)) return false;
  int steps = int(ceil(tf / uStep));
  float iso = uIso[uTo];
  float prev = sampleVolume(o);
  float prevSigma = sigmaAt(o, prev);
  float prevT = 0.0;
  ++gMarchSamples;
  int known = 0;
  for (int i = 1; i <= steps; ++i) {
#if SKIP_EMPTY
    int last = i;
    if (i > known && prevSigma == 0.0) {
      bool clear;
      int span = brickSpan(o, d, i, iso, prev, clear);
      if (clear) last = min(span, steps - 1); else known = span;
    }
    if (last > i) {
      i = last;
      prevT = min(float(i) * uStep, tf);
      prev = sampleVolume(o + d * prevT);
      prevSigma = sigmaAt(o + d * prevT, prev);
      ++gMarchSamples;
      continue;
    }
#endif
    float t = min(float(i) * uStep, tf);
    float s = sampleVolume(o + d * t);
    float sigma = sigmaAt(o + d * t, s);
    ++gMarchSamples;
    if (crosses(prev, s, iso)) {
      float tc = refineCrossing(o, d, prevT, t, prev - iso, s - iso, iso, uRefine);
      gMarchSamples += uint(uRefine);
#if CUT_SHAPES > 0
      if (cutDistance(o + d * tc, uTo) >= 0.0)
#endif
      {
        tHit = tc;
        vec3 ph = o + d * tHit;
        float sh = sigmaAt(ph, sampleVolume(ph));
        gMarchSamples += 1u;
        tau += 0.5 * (prevSigma + sh) * (tHit - prevT);
        return true;
      }
    }
    tau += 0.5 * (prevSigma + sigma) * (t - prevT);
    if (tau > kOpaqueDepth) return false;
    prev = s;
    prevSigma = sigma;
    prevT = t;
  }
  return false;
}
#endif
