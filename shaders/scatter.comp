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
//
// Work comes in chunks (common/work.glsl) over one index space per pixel and frame: Scatter's
// (primary i, secondary j) pairs k = i·S + j (S = 1 where the way out is not traced), then its
// max(1, P/2) environment directions for the rays that miss `to` (MIS); the other passes' P
// primaries. A chunk that starts inside a primary retraces that primary's first leg (the same
// random numbers, the same bits); only the pair with j = 0 adds the leg's own share. Slots:
// 0 = (layer sum, lobe weight sum), 1 = (miss share, attenuation sum).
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
#include "common/work.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uAttenuation;
// Volume samples taken and rays marched, for the samples-per-ray report.
#include "common/sample_count.glsl"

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

// What a pixel has gathered so far in this frame (slots 0 and 1 between chunks).
struct Sums {
  vec3 layer;
  float weight;  // Σ of the lobe weights (the paper lobe's self-normalization)
  vec3 miss;     // the MIS share of the rays that see the sky straight through
  float attenuation;
};

Sums loadSums() {
  vec4 a = workLoad(0), b = workLoad(1);
  return Sums(a.rgb, a.a, b.rgb, b.a);
}

void storeSums(Sums s) {
  workStore(0, vec4(s.layer, s.weight));
  workStore(1, vec4(s.miss, s.attenuation));
}

void writeResult(ivec2 px, vec3 layer, float attenuation, float coverage) {
  imageStore(uOut, px, vec4(layer, coverage));
  imageStore(uAttenuation, px, vec4(vec3(attenuation), coverage));
}

// Every chunk of every pixel reports its samples and rays, early exits included (zero).
void countWork() {
  countSamples(gMarchSamples);
  countRays(gRays);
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

// MIS counts: every lobe sample, and max(1, P/2) environment directions for the sky straight
// through.
float missLobeCount() { return float(uPrimary); }
float missEnvironmentCount() { return float(max(1, uPrimary / 2)); }
#endif

// Primary i's direction in the transmission lobe about `axis`, and its weight (the paper
// lobe's (a·d)^q; 1 for the Phong lobe, sampled exactly).
vec3 primaryDirection(ivec2 px, int i, vec3 axis, float q, out float w) {
#if LOBE == 0
  vec3 d = focusDirection(foldToHemisphere(sphereSample(px, i, uPrimary, kSaltPrimary), axis),
                          axis, uAlphaT[uFrom]);
  w = lobeWeight(dot(axis, d), q);
  return d;
#else
  w = 1.0;
  return phongLobe(uniform2D(px, i, uPrimary, kSaltPrimary), axis, q);
#endif
}

#if MODE == 2
// ---- Transmission: the whole way through, to the environment behind ----------------------

#if LIGHT_CACHE
// The lobe-convolved cache at the first hit: no rays. (The lobe's few outward directions see
// the cache's light too, where the traced estimators see none.) The whole frame is one sample.
void transmissionSample(ivec2 px, int i, vec3 o, vec3 axis, vec3 n1, float q, inout Sums s) {
  vec4 c = lightCacheConvolved(o, axis, shPhongBands(q));
  s.layer += c.rgb;
  s.attenuation += min(c.a, 1.0);
  s.weight += 1.0;
}
#elif SAMPLER == 2
// By MIS: the lobe and the environment, half the samples each; each sample adds
// g L T / (n_l p + n_e p_e) (lobeDensities). Unbiased for the lobe's limit, also the paper's
// (its self-normalization is replaced by the exact Z). weight: the lobe samples' weights, for
// the attenuation's mean.
void transmissionSample(ivec2 px, int i, vec3 o, vec3 axis, vec3 n1, float q, inout Sums s) {
  int n = uPrimary;
  float nl = n == 1 ? 0.5 : float((n + 1) / 2), ne = n == 1 ? 0.5 : float(n / 2);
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
  if (lobe) s.weight += w;
  if (g <= 0.0 || dot(d, n1) >= 0.0) return;  // outside the lobe, or back out
  float T = transmittanceToExit(o, d);
  s.layer += environment(d) * T * (g / (nl * pl + ne * pe));
  if (lobe) s.attenuation += w * T;
}
#else
// The lobe's own directions, each reading the environment behind through its transmittance.
void transmissionSample(ivec2 px, int i, vec3 o, vec3 axis, vec3 n1, float q, inout Sums s) {
  float w;
  vec3 d = primaryDirection(px, i, axis, q, w);
  s.weight += w;
  if (dot(d, n1) >= 0.0 || w == 0.0) return;  // points back out of the surface
  float T = transmittanceToExit(o, d);
  s.layer += w * environment(d) * T;
  s.attenuation += w * T;
}
#endif

vec3 transmissionLayer(Sums s, out float attenuation) {
#if LIGHT_CACHE
  attenuation = s.attenuation;
  return uKt[uFrom] * s.layer;
#elif SAMPLER == 2
  attenuation = s.weight > 0.0 ? s.attenuation / s.weight : 0.0;
  return uKt[uFrom] * s.layer;
#else
#if LOBE == 0
  float norm = s.weight > 0.0 ? 1.0 / s.weight : 0.0;
#else
  float norm = 1.0 / float(uPrimary);
#endif
  attenuation = s.attenuation * norm;
  return uKt[uFrom] * s.layer * norm;
#endif
}

#else
// ---- Scatter and FastScatter: the first leg to surface `to`, then the way out ------------

// The first leg of primary i: its direction and weight, the transmittance to `to` (or to the
// exit when it misses), and where it meets `to`.
struct Leg {
  vec3 d;
  float w;
  bool inward;   // false: points back out of the surface (or has no weight): adds nothing
  bool reached;  // met `to` at p2, normal n2 (facing the arriving ray)
  float T;
  vec3 p2, n2;
};

Leg firstLeg(ivec2 px, int i, vec3 o, vec3 axis, vec3 n1, float q) {
  Leg leg;
  leg.d = primaryDirection(px, i, axis, q, leg.w);
  leg.inward = dot(leg.d, n1) < 0.0 && leg.w != 0.0;
  leg.reached = false;
  leg.T = 0.0;
  leg.p2 = leg.n2 = vec3(0.0);
  if (!leg.inward) return leg;
  float t2, tau1;
  ++gRays;
  leg.reached = marchToSurface(o, leg.d, t2, tau1);
  leg.T = exp(-tau1);
  if (leg.reached) {
    leg.p2 = o + leg.d * t2;
    vec3 g = volumeGradient(leg.p2);
    leg.n2 = dot(g, g) > 0.0 ? normalize(g) : -leg.d;
    if (dot(leg.n2, leg.d) > 0.0) leg.n2 = -leg.n2;  // face the arriving ray
  }
  return leg;
}

#if MODE == 0 && !LIGHT_CACHE
// One direction j of the diffuse way out from p2 (normal n2), stream index `index`: its share
// of (k_d/π) ∫ L(ω) T(p2 → exit, ω) (n2·ω) dω without the albedo, so that the m = uSecondary
// shares add up to the estimate.
vec3 wayOutSample(ivec2 px, vec3 p2, vec3 n2, int index, int j) {
  int m = uSecondary, perFrame = uPrimary * uSecondary;
#if SAMPLER == 0
  vec3 d2 = foldToHemisphere(sphereSample(px, index, perFrame, kSaltSecondary), n2);
  return environment(d2) * transmittanceToExit(p2, d2) * max(dot(n2, d2), 0.0) * (2.0 / float(m));
#elif SAMPLER == 1
  vec3 d2 = cosineHemisphere(uniform2D(px, index, perFrame, kSaltSecondary), n2);
  return environment(d2) * transmittanceToExit(p2, d2) / float(m);
#else
  // n_b cosine and n_e environment samples; one sample picks its technique by a coin (the
  // first uniform's lower or upper half, rescaled), so both still count half.
  float nb = m == 1 ? 0.5 : float((m + 1) / 2), ne = m == 1 ? 0.5 : float(m / 2);
  vec2 u = uniform2D(px, index, perFrame, kSaltSecondary);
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
  if (c <= 0.0) return vec3(0.0);  // below the surface: no light, and nothing to march
  float pb = c / kPi;
  return environment(d2) * transmittanceToExit(p2, d2) * (pb / (nb * pb + ne * pe));
#endif
}
#endif

// The leg's own share, added once per primary (with its first pair): the lobe weight, the
// attenuation, the sky seen straight through when it misses `to`, and the whole way out where
// it is not traced (FastScatter, a light cache).
void addLeg(Leg leg, vec3 axis, float q, inout Sums s) {
  s.weight += leg.w;
  if (!leg.inward) return;
  s.attenuation += leg.w * leg.T;
  if (!leg.reached) {
    if (uMissEnvironment == 0) return;
#if MODE == 0 && SAMPLER == 2
    // The sky seen straight through: its MIS share (the environment's own samples come last).
    float g, pl;
    lobeDensities(axis, leg.d, q, g, pl);
    s.miss += environment(leg.d) * leg.T *
              (g / (missLobeCount() * pl + missEnvironmentCount() * environmentPdf(leg.d)));
#else
    s.layer += leg.w * environment(leg.d) * leg.T;
#endif
    return;
  }
  vec3 albedo = uKd[uTo] * uAlbedo[uTo];
#if LIGHT_CACHE
  s.layer += leg.w * albedo * lightCacheConvolved(leg.p2, leg.n2, kShCosineBands).rgb * (leg.T / kPi);
#elif MODE == 1 && WAY_OUT == 1
  vec4 e[kShCoeffs];
  for (int k = 0; k < kShCoeffs; ++k) e[k] = uEnvSh[k];
  s.layer += leg.w * albedo * max(shConvolve(e, leg.n2, kShCosineBands).rgb, vec3(0.0)) *
             (leg.T * leg.T / kPi);
#elif MODE == 1
  s.layer += leg.w * albedo * environment(reflect(leg.d, leg.n2)) * leg.T * leg.T;
#endif
}

#if MODE == 0 && SAMPLER == 2
// Environment direction j for the rays that never meet `to`: its MIS share of k_t ∫ g L T
// [miss] (one that meets `to` adds nothing here: the lobe samples count it).
void missSample(ivec2 px, int j, vec3 o, vec3 axis, vec3 n1, float q, inout Sums s) {
  float pe;
  vec3 d = sampleEnvironment(uniform2D(px, j, max(1, uPrimary / 2), kSaltMiss), pe);
  float g, pl;
  lobeDensities(axis, d, q, g, pl);
  if (g <= 0.0 || dot(d, n1) >= 0.0) return;
  float t2, tau;
  ++gRays;
  if (marchToSurface(o, d, t2, tau)) return;
  s.miss += environment(d) * exp(-tau) * (g / (missLobeCount() * pl + missEnvironmentCount() * pe));
}
#endif

// Samples [begin, end) of the index space: pairs (i, j) = (k / S, k mod S), then the miss
// directions.
void scatterSamples(ivec2 px, int begin, int end, vec3 o, vec3 axis, vec3 n1, float q,
                    inout Sums s) {
#if MODE == 0 && !LIGHT_CACHE
  int perPrimary = uSecondary;
#else
  int perPrimary = 1;
#endif
  int pairs = uPrimary * perPrimary;
  Leg leg;
  int legOf = -1;
  for (int k = begin; k < end; ++k) {
    if (k >= pairs) {
#if MODE == 0 && SAMPLER == 2
      missSample(px, k - pairs, o, axis, n1, q, s);
#endif
      continue;
    }
    int i = k / perPrimary, j = k - i * perPrimary;
    if (legOf != i) {
      leg = firstLeg(px, i, o, axis, n1, q);
      legOf = i;
    }
    if (j == 0) addLeg(leg, axis, q, s);
#if MODE == 0 && !LIGHT_CACHE
    if (leg.reached) {
      vec3 albedo = uKd[uTo] * uAlbedo[uTo];
      s.layer += leg.w * albedo * wayOutSample(px, leg.p2, leg.n2, i * uSecondary + j, j) * leg.T;
    }
#endif
  }
}

vec3 scatterLayer(Sums s, out float attenuation) {
#if LOBE == 0
  float norm = s.weight > 0.0 ? 1.0 / s.weight : 0.0;
#else
  float norm = 1.0 / float(uPrimary);
#endif
  attenuation = s.attenuation * norm;
  return uKt[uFrom] * (s.layer * norm + s.miss);
}
#endif

void main() {
  ivec2 px = workPixel();
  if (px.x < 0 || any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  int first = int(P.w + 0.5);
  if (P.w < 0.0 || first != uFrom) {
    if (lastChunk()) writeResult(px, vec3(0.0), 0.0, 0.0);
    return;
  }
  vec3 n1 = texelFetch(uNormal, px, 0).xyz;
  vec3 v = normalize(uEye - P.xyz);
  vec3 axis = -v;
#if REFRACTION
  axis = refract(-v, n1, 1.0 / uIor[uFrom]);
  if (dot(axis, axis) == 0.0) {  // total internal reflection: nothing is transmitted
    if (lastChunk()) writeResult(px, vec3(0.0), 0.0, 1.0);
    return;
  }
#endif
  float q = uQ[uFrom];
  vec3 o = P.xyz;

  Sums s = loadSums();
#if MODE == 2
  for (int i = uChunkBegin; i < uChunkEnd; ++i) transmissionSample(px, i, o, axis, n1, q, s);
#else
  scatterSamples(px, uChunkBegin, uChunkEnd, o, axis, n1, q, s);
#endif
  if (lastChunk()) {
    float attenuation;
#if MODE == 2
    vec3 layer = transmissionLayer(s, attenuation);
#else
    vec3 layer = scatterLayer(s, attenuation);
#endif
    writeResult(px, layer, attenuation, 1.0);
  } else {
    storeSums(s);
  }
  countWork();
  workCheck();
}
