// The paper's scattering layers (section 6), one body for three passes (MODE):
//   0 Scatter:      a transmitted ray leaves the first surface in a Phong lobe (exponent q)
//                   around the refracted (or straight) direction, is attenuated to the surface
//                   `to`, reflects there into the hemisphere (diffuse, k_d of that surface) and
//                   is traced, attenuated, out of the volume to the environment.
//   1 FastScatter:  the same first leg; the way out is not traced: the attenuation gathered so
//                   far is squared and the environment is read in the mirrored direction (or,
//                   WAY_OUT 1, its irradiance about the second surface's normal, prefiltered).
//   2 Transmission: the transmitted ray goes through the whole volume, attenuated, and reads
//                   the environment behind it (backlit translucency).
//
// The transmission lobe (LOBE), what the layer converges to; n1 is the first surface's normal
// (facing the viewer), a the lobe's axis, T the transmittance:
//   0 paper  the paper's eqs. 6–10: uniform directions folded about a (eq. 6) and focused
//            (eq. 7), layer = k_t · Σ wᵢ Lᵢ / Σ wᵢ, wᵢ = (a·dᵢ)^q. Its lobe is the weight times
//            the focusing density, narrower than (a·d)^q. Σ w counts the directions that point
//            back out, which carry no light: at most k_t·k_d in the white furnace.
//   1 phong  the normalized Phong lobe p(d) = (q+1)/2π (a·d)^q sampled exactly with its
//            density, layer = k_t · E[L [d·n1 < 0]] (unbiased, no threshold). Furnace, a lobe
//            wholly inward: k_t·k_d (Scatter, FastScatter), k_t (Transmission).
// How the light is gathered after the first leg (SAMPLER; unbiased each, same target):
//   Scatter's way out from the second surface, (k_d/π) ∫ L T (n2·ω) dω:
//   0 paper       uniform hemisphere directions (eq. 6 fold): k_d · 2/N Σ L T (n2·ω)
//   1 importance  cosine-weighted directions: k_d · 1/N Σ L T
//   2 mis         half cosine, half the environment by its luminance
//                 (common/environment_sampling.glsl; one sample: a coin), balance heuristic:
//                 each sample adds k_d · f / (n_b p_b + n_e p_e), f = L T (n2·ω)/π with the
//                 sample's traced transmittance. Furnace: k_d in expectation.
//   Scatter, SAMPLER 2, also the rays that never meet `to` and see the sky straight through:
//   that part, k_t ∫ g L T [miss], by MIS of the lobe samples with max(1, P/2) environment
//   directions, g the normalized lobe (for the paper's, w p_f / Z: common/paper_lobe.glsl).
//   Transmission's read behind, SAMPLER 2: half the rays from the lobe, half from the
//   environment, balance heuristic on k_t g L T [d·n1 < 0]; furnace k_t in expectation.
// With a light cache (LIGHT_CACHE), the way out is read from it instead of traced: Scatter and
// FastScatter take k_d · E(p2, n2)/π from its irradiance, Transmission takes the lobe-convolved
// cache at the first hit, k_t · Σ_l Λ_l(q) c_lm Y_lm(a), with no rays at all. Converges to the
// cache's answer (order-2 spherical harmonics on a coarse grid), not the traced one.
#include "common/volume.glsl"
#include "common/surfaces.glsl"
#include "common/sample_source.glsl"
#include "common/sampling.glsl"
#include "common/environment.glsl"
#include "common/transfer.glsl"
uniform float uIso[NUM_SURFACES];
#include "common/scatter_march.glsl"
#if SAMPLER == 2
#include "common/environment_sampling.glsl"
#include "common/paper_lobe.glsl"
#endif
#if LIGHT_CACHE || WAY_OUT == 1
#include "common/sh.glsl"
#endif
#if LIGHT_CACHE
#include "common/light_cache.glsl"
#endif

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uAttenuation;
// Volume samples taken and rays marched, for the samples-per-ray report.
layout(std430, binding = 0) buffer SampleCount { uint uSamples; uint uRaysCast; };

uniform ivec2 uImageSize;
uniform vec3 uEye;
uniform float uKt[NUM_SURFACES];
uniform float uQ[NUM_SURFACES];
uniform float uAlphaT[NUM_SURFACES];  // eq. 10 focusing weight of the transmission lobe
uniform float uIor[NUM_SURFACES];
uniform float uKd[NUM_SURFACES];
uniform vec3 uAlbedo[NUM_SURFACES];
uniform int uFrom;
uniform int uPrimary;
uniform int uSecondary;
uniform int uMissEnvironment;  // a ray that never meets `to`: 1 reads the environment, 0 gives 0
#if WAY_OUT == 1
uniform vec4 uEnvSh[kShCoeffs];  // the environment's order-2 harmonics (RGB)
#endif

const uint kSaltPrimary = 11u;
const uint kSaltSecondary = 12u;
const uint kSaltMiss = 13u;

uint gRays = 0u;

// The one place a pixel's results are written (every early exit comes here too).
void writeResult(ivec2 px, vec3 layer, float attenuation, float coverage) {
  imageStore(uOut, px, vec4(layer, coverage));
  imageStore(uAttenuation, px, vec4(vec3(attenuation), coverage));
  atomicAdd(uSamples, gMarchSamples);
  atomicAdd(uRaysCast, gRays);
}

float transmittanceToExit(vec3 o, vec3 d) {
  ++gRays;
  return exp(-depthToExit(o, d));
}

// The normalized Phong lobe's density about a, per steradian.
float phongPdf(vec3 a, vec3 d, float q) {
  float c = dot(a, d);
  return c > 0.0 ? (q + 1.0) / (2.0 * kPi) * lobeWeight(c, q) : 0.0;
}

#if SAMPLER == 2
uniform float uLobeNorm[NUM_SURFACES];  // Z = E[w] over the paper's focused directions

// At direction d: the lobe g the layer integrates against (normalized) and the density p of
// the directions the lobe technique draws (the same for the Phong lobe; the focusing density
// for the paper's, whose lobe is g = w p_f / Z).
void lobeDensities(vec3 a, vec3 d, float q, out float g, out float p) {
#if LOBE == 0
  float c = dot(a, d);
  p = focusDensity(c, uAlphaT[uFrom]);
  g = lobeWeight(c, q) * p / uLobeNorm[uFrom];
#else
  p = phongPdf(a, d, q);
  g = p;
#endif
}

// A direction of the lobe technique from two uniforms.
vec3 lobeSample(vec2 u, vec3 a, float q) {
#if LOBE == 0
  return focusDirection(foldToHemisphere(uniformSphere(u), a), a, uAlphaT[uFrom]);
#else
  return phongLobe(u, a, q);
#endif
}
#endif

#if MODE == 0
// The diffuse way out from p2 (normal n2): (k_d/π) ∫ L(ω) T(p2 → exit, ω) (n2·ω) dω without the
// albedo, by `uSecondary` directions of stream index base.
vec3 wayOut(ivec2 px, vec3 p2, vec3 n2, int base) {
  vec3 sum = vec3(0.0);
  int m = uSecondary, perFrame = uPrimary * uSecondary;
#if SAMPLER == 0
  for (int j = 0; j < m; ++j) {
    vec3 d2 = foldToHemisphere(sphereSample(px, base + j, perFrame, kSaltSecondary), n2);
    sum += environment(d2) * transmittanceToExit(p2, d2) * max(dot(n2, d2), 0.0);
  }
  return sum * (2.0 / float(m));
#elif SAMPLER == 1
  for (int j = 0; j < m; ++j) {
    vec3 d2 = cosineHemisphere(uniform2D(px, base + j, perFrame, kSaltSecondary), n2);
    sum += environment(d2) * transmittanceToExit(p2, d2);
  }
  return sum / float(m);
#else
  // n_b cosine and n_e environment samples; one sample picks its technique by a coin (the
  // first uniform's lower or upper half, rescaled), so both still count half.
  float nb = m == 1 ? 0.5 : float((m + 1) / 2), ne = m == 1 ? 0.5 : float(m / 2);
  for (int j = 0; j < m; ++j) {
    vec2 u = uniform2D(px, base + j, perFrame, kSaltSecondary);
    bool lobe = m == 1 ? u.x < 0.5 : j < (m + 1) / 2;
    if (m == 1) u.x = lobe ? 2.0 * u.x : 2.0 * u.x - 1.0;
    vec3 d2;
    float pe;
    if (lobe) {
      d2 = cosineHemisphere(u, n2);
      pe = environmentPdf(d2);
    } else {
      d2 = sampleEnvironment(u, pe);
    }
    float c = dot(n2, d2);
    if (c <= 0.0) continue;  // below the surface: no light, and nothing to march
    float pb = c / kPi;
    sum += environment(d2) * transmittanceToExit(p2, d2) * (pb / (nb * pb + ne * pe));
  }
  return sum;
#endif
}
#endif

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  int first = int(P.w + 0.5);
  if (P.w < 0.0 || first != uFrom) {
    writeResult(px, vec3(0.0), 0.0, 0.0);
    return;
  }
  vec3 n1 = texelFetch(uNormal, px, 0).xyz;
  vec3 v = normalize(uEye - P.xyz);
  vec3 axis = -v;
#if REFRACTION
  axis = refract(-v, n1, 1.0 / uIor[uFrom]);
  if (dot(axis, axis) == 0.0) {  // total internal reflection: nothing is transmitted
    writeResult(px, vec3(0.0), 0.0, 1.0);
    return;
  }
#endif
  float q = uQ[uFrom];
  vec3 o = P.xyz;

#if MODE == 2 && LIGHT_CACHE
  // The lobe-convolved cache at the first hit: no rays. (The lobe's few outward directions see
  // the cache's light too, where the traced estimators see none.)
  vec4 c = lightCacheConvolved(o, axis, shPhongBands(q));
  writeResult(px, uKt[uFrom] * c.rgb, min(c.a, 1.0), 1.0);
  return;
#elif MODE == 2 && SAMPLER == 2
  // Transmission by MIS: the lobe and the environment, half the samples each; each sample
  // adds g L T / (n_l p + n_e p_e) (lobeDensities). Unbiased for the lobe's limit, also the
  // paper's (its self-normalization is replaced by the exact Z).
  int n = uPrimary;
  float nl = n == 1 ? 0.5 : float((n + 1) / 2), ne = n == 1 ? 0.5 : float(n / 2);
  vec3 sum = vec3(0.0);
  float attenuation = 0.0, attWeight = 0.0;
  for (int i = 0; i < n; ++i) {
    vec2 u = uniform2D(px, i, n, kSaltPrimary);
    bool lobe = n == 1 ? u.x < 0.5 : i < (n + 1) / 2;
    if (n == 1) u.x = lobe ? 2.0 * u.x : 2.0 * u.x - 1.0;
    vec3 d;
    float pe;
    if (lobe) {
      d = lobeSample(u, axis, q);
      pe = environmentPdf(d);
    } else {
      d = sampleEnvironment(u, pe);
    }
    float g, pl;
    lobeDensities(axis, d, q, g, pl);
    float w = lobeWeight(dot(axis, d), q);
    if (lobe) attWeight += w;
    if (g <= 0.0 || dot(d, n1) >= 0.0) continue;  // outside the lobe, or back out
    float T = transmittanceToExit(o, d);
    sum += environment(d) * T * (g / (nl * pl + ne * pe));
    if (lobe) attenuation += w * T;
  }
  writeResult(px, uKt[uFrom] * sum, attWeight > 0.0 ? attenuation / attWeight : 0.0, 1.0);
  return;
#else
  vec3 sum = vec3(0.0), sumMiss = vec3(0.0);
  float attenuation = 0.0;
  float weightSum = 0.0;
#if MODE == 0 && SAMPLER == 2
  // The rays that never meet `to` see the sky, and a sun, straight through: that part of the
  // lobe's integral is taken by MIS of every lobe sample with max(1, P/2) extra directions
  // from the environment (which need no way out: one that meets `to` adds nothing here).
  int missSamples = max(1, uPrimary / 2);
  float nl = float(uPrimary), ne = float(missSamples);
#endif
  for (int i = 0; i < uPrimary; ++i) {
#if LOBE == 0
    vec3 d1 = focusDirection(foldToHemisphere(sphereSample(px, i, uPrimary, kSaltPrimary), axis),
                             axis, uAlphaT[uFrom]);
    float w = lobeWeight(dot(axis, d1), q);
#else
    vec3 d1 = phongLobe(uniform2D(px, i, uPrimary, kSaltPrimary), axis, q);
    float w = 1.0;
#endif
    weightSum += w;
    if (dot(d1, n1) >= 0.0 || w == 0.0) continue;  // points back out of the surface
    vec3 L = vec3(0.0);
    float T1;
#if MODE == 2
    T1 = transmittanceToExit(o, d1);
    L = environment(d1) * T1;
#else
    float t2, tau1;
    ++gRays;
    if (!marchToSurface(o, d1, t2, tau1)) {
      T1 = exp(-tau1);
#if MODE == 0 && SAMPLER == 2
      // The sky seen straight through: its MIS share (the environment's own samples below).
      if (uMissEnvironment != 0) {
        float g, pl;
        lobeDensities(axis, d1, q, g, pl);
        sumMiss += environment(d1) * T1 * (g / (nl * pl + ne * environmentPdf(d1)));
      }
#else
      if (uMissEnvironment != 0) L = environment(d1) * T1;
#endif
    } else {
      T1 = exp(-tau1);
      vec3 p2 = o + d1 * t2;
      vec3 g = volumeGradient(p2);
      vec3 n2 = dot(g, g) > 0.0 ? normalize(g) : -d1;
      if (dot(n2, d1) > 0.0) n2 = -n2;  // face the arriving ray
      vec3 albedo = uKd[uTo] * uAlbedo[uTo];
#if LIGHT_CACHE
      L = albedo * lightCacheConvolved(p2, n2, kShCosineBands).rgb * (T1 / kPi);
#elif MODE == 1 && WAY_OUT == 1
      vec4 e[kShCoeffs];
      for (int k = 0; k < kShCoeffs; ++k) e[k] = uEnvSh[k];
      L = albedo * max(shConvolve(e, n2, kShCosineBands).rgb, vec3(0.0)) * (T1 * T1 / kPi);
#elif MODE == 1
      L = albedo * environment(reflect(d1, n2)) * T1 * T1;
#else
      L = albedo * wayOut(px, p2, n2, i * uSecondary) * T1;
#endif
    }
#endif
    sum += w * L;
    attenuation += w * T1;
  }
#if LOBE == 0
  float norm = weightSum > 0.0 ? 1.0 / weightSum : 0.0;
#else
  float norm = 1.0 / float(uPrimary);
#endif
#if MODE == 0 && SAMPLER == 2
  if (uMissEnvironment != 0)
    for (int j = 0; j < missSamples; ++j) {
      float pe;
      vec3 d = sampleEnvironment(uniform2D(px, j, missSamples, kSaltMiss), pe);
      float g, pl;
      lobeDensities(axis, d, q, g, pl);
      if (g <= 0.0 || dot(d, n1) >= 0.0) continue;
      float t2, tau;
      ++gRays;
      if (marchToSurface(o, d, t2, tau)) continue;  // meets `to`: the lobe samples count it
      sumMiss += environment(d) * exp(-tau) * (g / (nl * pl + ne * pe));
    }
#endif
  writeResult(px, uKt[uFrom] * (sum * norm + sumMiss), attenuation * norm, 1.0);
#endif
}
