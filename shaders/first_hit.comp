// FirstHit: march each camera ray to the first isosurface of the set, refine the crossing by
// bisection plus a final secant step, and write the G-buffer every other pass reads. With a cut
// (CUT_SHAPES > 0), a crossing inside what the cut removes for its surface does not count, and
// with caps the cut's boundary where it passes through a surface's own material is a hit too:
// the cap, with the cut's normal, flagged in uCap.
#include "common/camera.glsl"
#include "common/volume.glsl"
#include "common/surfaces.glsl"
// One ray per pixel, no samples to split: chunks are tiles only, and the invocation's check
// (common/work.glsl) says when a march at a fine step outran the driver's loop limit.
#define WORK_SLOTS 0
#include "common/work.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uPosition;  // xyz, w = surface (−1 miss)
layout(rgba32f, binding = 1) uniform writeonly image2D uNormal;
layout(rgba32f, binding = 2) uniform writeonly image2D uDepth;
layout(rgba32f, binding = 3) uniform writeonly image2D uMask;
layout(rgba32f, binding = 4) uniform writeonly image2D uAlbedoOut;
layout(rgba32f, binding = 5) uniform writeonly image2D uCap;  // 1 where the hit is a cut's cap

uniform float uIso[NUM_SURFACES];
uniform float uStep;  // world units
uniform int uRefine;
uniform vec3 uAlbedo[NUM_SURFACES];  // k_d · colour

#if SKIP_EMPTY
#include "common/empty_space.glsl"
int skipEmpty(Ray ray, float t0, int i, float prev) {
  return lastStepInEmptyBrick(ray.o, ray.d, t0, uStep, i, prev);
}
#endif

const float kMissDepth = 1e10;

// Volume samples taken by the march (refinement included), summed over all rays.
#include "common/sample_count.glsl"

void main() {
  ivec2 px = workPixel();
  if (px.x < 0 || any(greaterThanEqual(px, uImageSize))) return;
  Ray ray = cameraRay(px);

  float tHit = -1.0;
  int surface = -1;
  bool cap = false;
  uint marched = 0u;
  float tNear, tFar;
  if (intersectBox(ray.o, ray.d, tNear, tFar)) {
    float t0 = max(tNear, 0.0);
    float prev = sampleVolume(ray.o + ray.d * t0);
    float prevT = t0;
    marched = 1;
#if CUT_SHAPES > 0
    float prevCut[NUM_SURFACES];
    for (int k = 0; k < NUM_SURFACES; ++k) prevCut[k] = cutDistance(ray.o + ray.d * t0, k);
#endif
    int steps = int(ceil((tFar - t0) / uStep));
    for (int i = 1; i <= steps && surface < 0; ++i) {
#if SKIP_EMPTY
      int last = min(skipEmpty(ray, t0, i, prev), steps - 1);
      if (last > i) {
        // Land on the brick's last sample: it becomes the start of the next bracket.
        i = last;
        prevT = t0 + float(i) * uStep;
        prev = sampleVolume(ray.o + ray.d * prevT);
        ++marched;
#if CUT_SHAPES > 0
        for (int k = 0; k < NUM_SURFACES; ++k) prevCut[k] = cutDistance(ray.o + ray.d * prevT, k);
#endif
        continue;
      }
#endif
      float t = min(t0 + float(i) * uStep, tFar);
      float s = sampleVolume(ray.o + ray.d * t);
      ++marched;
      float best = t + 1.0;
      for (int k = 0; k < NUM_SURFACES; ++k) {
        float fa = prev - uIso[k];
        float fb = s - uIso[k];
        if (fa == fb || fa * fb > 0.0) continue;
        float tk = fa == 0.0 ? prevT : refineCrossing(ray.o, ray.d, prevT, t, fa, fb, uIso[k], uRefine);
#if CUT_SHAPES > 0
        if (cutDistance(ray.o + ray.d * tk, k) < 0.0) continue;  // removed for this surface
#endif
        if (tk < best) {
          best = tk;
          surface = k;
          cap = false;
        }
      }
#if CUT_SHAPES > 0
      for (int k = 0; k < NUM_SURFACES; ++k) {
        float dk = cutDistance(ray.o + ray.d * t, k);
        float dPrev = prevCut[k];
        prevCut[k] = dk;
#if CUT_CAPS
        if ((dPrev < 0.0) == (dk < 0.0)) continue;
        float tb = refineCut(ray.o, ray.d, prevT, t, dPrev, dk, k, uRefine);
        if (tb >= best) continue;
        int group;
        cutDistance(ray.o + ray.d * tb, k, group);
        if (group < 0 || !kCutGroupCaps[group]) continue;
        ++marched;
        if (!cutIsMaterialOf(sampleVolume(ray.o + ray.d * tb), k, uIso)) continue;
        best = tb;
        surface = k;
        cap = true;
#endif
      }
#endif
      if (surface >= 0) tHit = best;
      prev = s;
      prevT = t;
    }
  }

  if (surface >= 0) marched += uint(uRefine);
  countSamples(marched);
  workCheck();
  if (surface < 0) {
    imageStore(uPosition, px, vec4(0.0, 0.0, 0.0, -1.0));
    imageStore(uNormal, px, vec4(0.0));
    imageStore(uDepth, px, vec4(vec3(kMissDepth), 0.0));
    imageStore(uMask, px, vec4(0.0));
    imageStore(uAlbedoOut, px, vec4(0.0));
    imageStore(uCap, px, vec4(0.0));
    return;
  }
  vec3 p = ray.o + ray.d * tHit;
  vec3 g = volumeGradient(p);
  float len = length(g);
  // Facing the side the ray came from; a zero gradient (plateau) faces the viewer.
  vec3 n = len > 1e-20 ? g / len : -ray.d;
#if CUT_SHAPES > 0
  if (cap) n = cutNormal(p, surface);
#endif
  if (dot(n, ray.d) > 0.0) n = -n;
  float z = tHit * dot(ray.d, uCamForward);
  imageStore(uPosition, px, vec4(p, float(surface)));
  imageStore(uNormal, px, vec4(n, 1.0));
  imageStore(uDepth, px, vec4(vec3(z), 1.0));
  imageStore(uMask, px, vec4(1.0));
  imageStore(uAlbedoOut, px, vec4(uAlbedo[surface], 1.0));
  imageStore(uCap, px, vec4(vec3(cap ? 1.0 : 0.0), 1.0));
}
