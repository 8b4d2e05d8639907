// The paper's scattering layers (section 6), one body for three passes (MODE):
//   0 Scatter:      a transmitted ray leaves the first surface in a Phong lobe (exponent q)
//                   around the refracted (or straight) direction, is attenuated to the surface
//                   `to`, reflects there into the hemisphere (diffuse, k_d of that surface) and
//                   is traced, attenuated, out of the volume to the environment.
//   1 FastScatter:  the same first leg; the way out is not traced: the attenuation gathered so
//                   far is squared and the environment is read in the mirrored direction.
//   2 Transmission: the transmitted ray goes through the whole volume, attenuated, and reads
//                   the environment behind it (backlit translucency).
// Normalization: layer = k_t · Σ wᵢ Lᵢ / Σ wᵢ over lobe samples, wᵢ = (t·dᵢ)^q (the lobe
// weighted mean, as for the specular lobe); at the second surface the diffuse estimate is
// k_d · 2/N Σ L(ωⱼ)(n·ωⱼ) as in IsoBeauty. White furnace without attenuation: k_t·k_d (modes 0, 1).
#include "common/volume.glsl"
#include "common/surfaces.glsl"
#include "common/sample_source.glsl"
#include "common/sampling.glsl"
#include "common/environment.glsl"
#include "common/transfer.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uAttenuation;

uniform ivec2 uImageSize;
uniform vec3 uEye;
uniform float uIso[NUM_SURFACES];
uniform float uKt[NUM_SURFACES];
uniform float uQ[NUM_SURFACES];
uniform float uAlphaT[NUM_SURFACES];  // eq. 10 focusing weight of the transmission lobe
uniform float uIor[NUM_SURFACES];
uniform float uKd[NUM_SURFACES];
uniform vec3 uAlbedo[NUM_SURFACES];
uniform int uFrom;
uniform int uTo;
uniform int uPrimary;
uniform int uSecondary;
uniform float uStep;  // world units
uniform int uRefine;
uniform int uMissEnvironment;  // a ray that never meets `to`: 1 reads the environment, 0 gives 0

const uint kSaltPrimary = 11u;
const uint kSaltSecondary = 12u;

// Optical depth from o along d to the box exit, through every surface.
float depthToExit(vec3 o, vec3 d) {
  float tn, tf;
  if (!intersectBox(o, d, tn, tf)) return 0.0;
  float tau = 0.0;
  float prevSigma = extinction(sampleVolume(o));
  for (float t = uStep; ; t += uStep) {
    float tc = min(t, tf);
    float sigma = extinction(sampleVolume(o + d * tc));
    tau += 0.5 * (prevSigma + sigma) * (tc - (t - uStep));
    prevSigma = sigma;
    if (tc >= tf || tau > kOpaqueDepth) break;
  }
  return tau;
}

// March to the crossing of surface `to`; optical depth on the way. False when the ray leaves
// the volume first (tau then holds the depth to the exit).
bool marchToSurface(vec3 o, vec3 d, out float tHit, out float tau) {
  tau = 0.0;
  tHit = -1.0;
  float tn, tf;
  if (!intersectBox(o, d, tn, tf)) return false;
  float prev = sampleVolume(o);
  float prevSigma = extinction(prev);
  float prevT = 0.0;
  float iso = uIso[uTo];
  for (float t = uStep; prevT < tf; t += uStep) {
    float tc = min(t, tf);
    float s = sampleVolume(o + d * tc);
    float sigma = extinction(s);
    if (crosses(prev, s, iso)) {
      tHit = refineCrossing(o, d, prevT, tc, prev - iso, s - iso, iso, uRefine);
      float sh = extinction(sampleVolume(o + d * tHit));
      tau += 0.5 * (prevSigma + sh) * (tHit - prevT);
      return true;
    }
    tau += 0.5 * (prevSigma + sigma) * (tc - prevT);
    if (tau > kOpaqueDepth) return false;
    prev = s;
    prevSigma = sigma;
    prevT = tc;
  }
  return false;
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  int first = int(P.w + 0.5);
  if (P.w < 0.0 || first != uFrom) {
    imageStore(uOut, px, vec4(0.0));
    imageStore(uAttenuation, px, vec4(0.0));
    return;
  }
  vec3 n1 = texelFetch(uNormal, px, 0).xyz;
  vec3 v = normalize(uEye - P.xyz);
  vec3 axis = -v;
#if REFRACTION
  axis = refract(-v, n1, 1.0 / uIor[uFrom]);
  if (dot(axis, axis) == 0.0) {  // total internal reflection: nothing is transmitted
    imageStore(uOut, px, vec4(0.0, 0.0, 0.0, 1.0));
    imageStore(uAttenuation, px, vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
#endif

  vec3 sum = vec3(0.0);
  float attenuation = 0.0;
  float weightSum = 0.0;
  for (int i = 0; i < uPrimary; ++i) {
    vec3 d1 = focusDirection(foldToHemisphere(sphereSample(px, i, uPrimary, kSaltPrimary), axis), axis, uAlphaT[uFrom]);
    float w = lobeWeight(dot(axis, d1), uQ[uFrom]);
    weightSum += w;
    if (dot(d1, n1) >= 0.0 || w == 0.0) continue;  // points back out of the surface
    // Marching starts on the surface itself: only surface `to` is looked for, so the start
    // (which sits exactly on `from`) is never mistaken for a crossing, and no path is skipped.
    vec3 o = P.xyz;
    vec3 L = vec3(0.0);
    float T1;
#if MODE == 2
    T1 = exp(-depthToExit(o, d1));
    L = environment(d1) * T1;
#else
    float t2, tau1;
    if (!marchToSurface(o, d1, t2, tau1)) {
      T1 = exp(-tau1);
      if (uMissEnvironment != 0) L = environment(d1) * T1;
    } else {
      T1 = exp(-tau1);
      vec3 p2 = o + d1 * t2;
      vec3 g = volumeGradient(p2);
      vec3 n2 = dot(g, g) > 0.0 ? normalize(g) : -d1;
      if (dot(n2, d1) > 0.0) n2 = -n2;  // face the arriving ray
      vec3 albedo = uKd[uTo] * uAlbedo[uTo];
#if MODE == 1
      L = albedo * environment(reflect(d1, n2)) * T1 * T1;
#else
      vec3 Lout = vec3(0.0);
      for (int j = 0; j < uSecondary; ++j) {
        vec3 d2 = foldToHemisphere(sphereSample(px, i * uSecondary + j, uPrimary * uSecondary, kSaltSecondary), n2);
        float tau2 = depthToExit(p2, d2);
        Lout += environment(d2) * exp(-tau2) * max(dot(n2, d2), 0.0);
      }
      L = albedo * Lout * (2.0 / float(uSecondary)) * T1;
#endif
    }
#endif
    sum += w * L;
    attenuation += w * T1;
  }
  float norm = weightSum > 0.0 ? 1.0 / weightSum : 0.0;
  imageStore(uOut, px, vec4(uKt[uFrom] * sum * norm, 1.0));
  imageStore(uAttenuation, px, vec4(vec3(attenuation * norm), 1.0));
}
