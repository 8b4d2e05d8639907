// AmbientOcclusion (paper, section 6): from each first hit, rays over the hemisphere around the
// normal, a few long steps each; a ray is blocked when it crosses any surface of the set. The
// layer is the fraction of rays that are never blocked. Rays come in chunks (common/work.glsl):
// slot 0 holds the open rays counted so far. With a physical cut (CUT_SHAPES > 0), a crossing
// inside what the cut removes does not block, and a cap (the cut face of a surface's material)
// does: light comes in through the opening.
#include "common/volume.glsl"
#include "common/surfaces.glsl"
#include "common/sample_source.glsl"
#include "common/work.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
// The variance of the fraction as an estimate, from the rays' own outcomes: p(1 − p)/(N − 1)
// (the sample variance of N Bernoulli outcomes over N); unknown (−1) for a single ray.
layout(rgba32f, binding = 1) uniform writeonly image2D uOutVariance;

uniform ivec2 uImageSize;
uniform float uIso[NUM_SURFACES];
uniform int uRays;
uniform int uSteps;
uniform float uStepLength;  // world units
uniform float uOffset;      // world units: start just off the surface
// Volume samples taken, for the samples-per-ray report (what empty-space skipping saves).
#include "common/sample_count.glsl"

const uint kSaltAo = 3u;

#if CUT_SHAPES > 0
// Whether the segment from sample j − 1 (value a, cut distances dPrev) to sample j (value b)
// meets surface k where the cut leaves it: a crossing outside the removed region, or a cap.
bool cutBlocks(vec3 origin, vec3 d, int j, float a, float b, int k, float dPrev, float dNow) {
  float t0 = float(j - 1) * uStepLength, t1 = float(j) * uStepLength;
  if (crosses(a, b, uIso[k])) {
    float fa = a - uIso[k], fb = b - uIso[k];
    float tc = t0 + (t1 - t0) * (fa == fb ? 0.5 : clamp(fa / (fa - fb), 0.0, 1.0));
    if (cutDistance(origin + d * tc, k) >= 0.0) return true;
  }
#if CUT_CAPS
  if ((dPrev < 0.0) != (dNow < 0.0)) {
    float tb = t0 + (t1 - t0) * clamp(dPrev / (dPrev - dNow), 0.0, 1.0);
    int group;
    cutDistance(origin + d * tb, k, group);
    if (group >= 0 && kCutGroupCaps[group] && cutIsMaterialOf(sampleVolume(origin + d * tb), k, uIso))
      return true;
  }
#endif
  return false;
}
#endif

#if SKIP_EMPTY
#include "common/empty_space.glsl"
#endif

void main() {
  ivec2 px = workPixel();
  if (px.x < 0 || any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  if (P.w < 0.0) {
    if (lastChunk()) {
      imageStore(uOut, px, vec4(0.0));
      imageStore(uOutVariance, px, vec4(0.0));
    }
    return;
  }
  vec3 n = texelFetch(uNormal, px, 0).xyz;
  vec3 origin = P.xyz + n * uOffset;
  float start = sampleVolume(origin);
  float open = workLoad(0).x;  // exact: counts stay far below 2^24
  uint marched = 0u;
  for (int i = uChunkBegin; i < uChunkEnd; ++i) {
    vec3 d = foldToHemisphere(sphereSample(px, i, uRays, kSaltAo), n);
    bool blocked = false;
    float prev = start;
#if CUT_SHAPES > 0
    float prevCut[NUM_SURFACES];
    for (int k = 0; k < NUM_SURFACES; ++k) prevCut[k] = cutDistance(origin, k);
#endif
    for (int j = 1; j <= uSteps && !blocked; ++j) {
      vec3 p = origin + d * (float(j) * uStepLength);
      vec3 u = toTexture(p);
      if (any(lessThan(u, vec3(0.0))) || any(greaterThan(u, vec3(1.0)))) break;  // left the volume
#if SKIP_EMPTY
      int last = min(lastStepInEmptyBrick(origin, d, 0.0, uStepLength, j, prev), uSteps);
      if (last > j) {
        // Land on the brick's last sample; nothing before it can cross a surface.
        j = last;
        prev = sampleVolume(origin + d * (float(j) * uStepLength));
        ++marched;
#if CUT_SHAPES > 0
        for (int k = 0; k < NUM_SURFACES; ++k)
          prevCut[k] = cutDistance(origin + d * (float(j) * uStepLength), k);
#endif
        continue;
      }
#endif
      float s = sampleVolume(p);
      ++marched;
#if CUT_SHAPES > 0
      for (int k = 0; k < NUM_SURFACES; ++k) {
        float dk = cutDistance(p, k);
        blocked = blocked || cutBlocks(origin, d, j, prev, s, k, prevCut[k], dk);
        prevCut[k] = dk;
      }
#else
      for (int k = 0; k < NUM_SURFACES; ++k) blocked = blocked || crosses(prev, s, uIso[k]);
#endif
      prev = s;
    }
    if (!blocked) open += 1.0;
  }
  countSamples(marched);
  countRays(uint(uChunkEnd - uChunkBegin));
  if (lastChunk()) {
    float ao = open / float(uRays);
    imageStore(uOut, px, vec4(vec3(ao), 1.0));
    float variance = uRays > 1 ? ao * (1.0 - ao) / float(uRays - 1) : -1.0;
    imageStore(uOutVariance, px, vec4(vec3(variance), 1.0));
  } else {
    workStore(0, vec4(open, 0.0, 0.0, 0.0));
  }
  workCheck();
}
