// IsoBeauty: the paper's beauty pass (section 6) for the first surface, lit by the environment.
//
// Normalization, per surface k with albedo kd·colour, specular ks, exponent s:
//   diffuse  = (kd/π) ∫_H L(ω) (n·ω) dω, estimated with N uniform hemisphere directions
//              (eq. 6 fold, pdf 1/2π) as  kd · 2/N Σ L(ωi)(n·ωi).  White furnace: = kd.
//   specular = ks · Σ L(ωi) w(ωi) [n·ωi > 0] / Σ w(ωi),  w = (r·ω)^s, ωi focused around the
//              mirror direction r by eqs. 7–10: a lobe-weighted mean of the radiance.
//              White furnace: = ks wherever the lobe lies above the surface.
//
// Samples come in chunks (common/work.glsl) over one index space per pixel: the diffuse
// samples [0, Nd), then the specular ones [Nd, Nd + Ns). Slots between chunks: 0 diffuse sum
// (a: its moments' count), 1–2 its moments' mean and M2, 3 specular sum (a: the paper's lobe
// weight sum), 4–6 the specular moments (plain or ratio).
#include "common/environment.glsl"
#include "common/sample_source.glsl"
#include "common/sampling.glsl"
#include "common/moments.glsl"
#if ESTIMATOR == 2
#include "common/environment_sampling.glsl"
#endif
#include "common/work.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uDiffuse;
layout(rgba32f, binding = 1) uniform writeonly image2D uSpecular;
// Each layer's variance as an estimate, from its own samples (common/moments.glsl).
layout(rgba32f, binding = 2) uniform writeonly image2D uDiffuseVariance;
layout(rgba32f, binding = 3) uniform writeonly image2D uSpecularVariance;

uniform ivec2 uImageSize;
uniform vec3 uEye;
uniform float uKd[NUM_SURFACES];
uniform float uKs[NUM_SURFACES];
uniform float uShininess[NUM_SURFACES];
uniform float uAlpha[NUM_SURFACES];  // eq. 10, from shininess and threshold
uniform vec3 uAlbedo[NUM_SURFACES];
uniform int uDiffuseSamples;
uniform int uSpecularSamples;

const uint kSaltDiffuse = 1u;
const uint kSaltSpecular = 2u;

// What a pixel has gathered so far in this frame.
struct Sums {
  vec3 diffuse;
  Moments dm;
  vec3 specular;
  float weight;  // the paper's Σ lobe weights
#if ESTIMATOR == 0
  RatioMoments sm;
#else
  Moments sm;
#endif
};

Sums loadSums() {
  Sums s;
  vec4 a = workLoad(0), b = workLoad(1), c = workLoad(2), d = workLoad(3);
  s.diffuse = a.rgb;
  s.dm = Moments(a.a, b.rgb, c.rgb);
  s.specular = d.rgb;
  s.weight = d.a;
  vec4 e = workLoad(4), f = workLoad(5);
#if ESTIMATOR == 0
  s.sm = RatioMoments(e.x, e.y, e.z, f.rgb, workLoad(6).rgb);
#else
  s.sm = Moments(e.a, e.rgb, f.rgb);
#endif
  return s;
}

void storeSums(Sums s) {
  workStore(0, vec4(s.diffuse, s.dm.n));
  workStore(1, vec4(s.dm.mean, 0.0));
  workStore(2, vec4(s.dm.m2, 0.0));
  workStore(3, vec4(s.specular, s.weight));
#if ESTIMATOR == 0
  workStore(4, vec4(s.sm.n, s.sm.w, s.sm.w2, 0.0));
  workStore(5, vec4(s.sm.w2y, 0.0));
  workStore(6, vec4(s.sm.w2y2, 0.0));
#else
  workStore(4, vec4(s.sm.mean, s.sm.n));
  workStore(5, vec4(s.sm.m2, 0.0));
#endif
}

#if ESTIMATOR == 0
// The paper: uniform sphere directions folded to the hemisphere (eq. 6), focused on the lobe
// (eqs. 7–10) and weighted by it.
void diffuseSample(ivec2 px, int i, vec3 n, inout Sums s) {
  vec3 d = foldToHemisphere(sphereSample(px, i, uDiffuseSamples, kSaltDiffuse), n);
  vec3 y = environment(d) * max(dot(n, d), 0.0);
  s.diffuse += y;
  momentsAdd(s.dm, y);
}

void specularSample(ivec2 px, int i, vec3 n, vec3 r, int k, inout Sums s) {
  vec3 rH = foldToHemisphere(sphereSample(px, i, uSpecularSamples, kSaltSpecular), r);
  vec3 w = focusDirection(rH, r, uAlpha[k]);
  float lobe = lobeWeight(dot(r, w), uShininess[k]);
  vec3 y = dot(n, w) > 0.0 ? environment(w) : vec3(0.0);
  if (dot(n, w) > 0.0) s.specular += environment(w) * lobe;
  s.weight += lobe;
  ratioAdd(s.sm, lobe, y);
}

void finish(Sums s, int k, out vec3 diffuse, out vec3 diffuseVariance, out vec3 specular,
            out vec3 specularVariance) {
  diffuse = s.diffuse * (uKd[k] * uAlbedo[k] * (2.0 / float(uDiffuseSamples)));
  vec3 dScale = uKd[k] * uAlbedo[k] * 2.0;
  diffuseVariance = varianceOfMean(s.dm);
  if (diffuseVariance.x >= 0.0) diffuseVariance *= dScale * dScale;
  specular = s.weight > 0.0 ? uKs[k] * s.specular / s.weight : vec3(0.0);
  specularVariance = varianceOfRatio(s.sm, s.weight > 0.0 ? s.specular / s.weight : vec3(0.0));
  if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
}
#elif ESTIMATOR == 2
// Multiple importance sampling: the first half of the samples from the lobe (cosine /
// Phong), the rest from the environment's own distribution, combined by the balance
// heuristic. With n_b and n_e samples per technique each sample adds f / (n_b p_b + n_e p_e),
// whichever technique drew it; with one sample it is plain importance sampling.
// Moments: the sum Σ cᵢ is N times the mean of N·cᵢ, and those are treated as N samples
// (they come from two techniques, so this is the variance of a comparable plain mean).
void diffuseSample(ivec2 px, int i, vec3 n, inout Sums s) {
  int nb = (uDiffuseSamples + 1) / 2, ne = uDiffuseSamples / 2;
  vec2 u = uniform2D(px, i, uDiffuseSamples, kSaltDiffuse);
  float pe;
  vec3 w;
  if (i < nb) {
    w = cosineHemisphere(u, n);
    pe = environmentPdf(w);
  } else {
    w = sampleEnvironment(u, pe);
  }
  float c = dot(n, w);
  if (c <= 0.0) {
    momentsAdd(s.dm, vec3(0.0));
    return;
  }
  float pb = c / kPi;
  vec3 term = environment(w) * (pb / (float(nb) * pb + float(ne) * pe));
  s.diffuse += term;
  momentsAdd(s.dm, term * float(uDiffuseSamples));
}

void specularSample(ivec2 px, int i, vec3 n, vec3 r, int k, inout Sums s) {
  float sh = uShininess[k];
  int nb = (uSpecularSamples + 1) / 2, ne = uSpecularSamples / 2;
  vec2 u = uniform2D(px, i, uSpecularSamples, kSaltSpecular);
  float pe;
  vec3 w;
  if (i < nb) {
    w = phongLobe(u, r, sh);
    pe = environmentPdf(w);
  } else {
    w = sampleEnvironment(u, pe);
  }
  float rc = dot(r, w);
  if (dot(n, w) <= 0.0 || rc <= 0.0) {
    momentsAdd(s.sm, vec3(0.0));
    return;
  }
  float pl = (sh + 1.0) / (2.0 * kPi) * lobeWeight(rc, sh);  // the normalized lobe
  vec3 term = environment(w) * (pl / (float(nb) * pl + float(ne) * pe));
  s.specular += term;
  momentsAdd(s.sm, term * float(uSpecularSamples));
}

void finish(Sums s, int k, out vec3 diffuse, out vec3 diffuseVariance, out vec3 specular,
            out vec3 specularVariance) {
  diffuse = s.diffuse * (uKd[k] * uAlbedo[k]);
  diffuseVariance = varianceOfMean(s.dm);
  if (diffuseVariance.x >= 0.0) diffuseVariance *= uKd[k] * uAlbedo[k] * uKd[k] * uAlbedo[k];
  specular = s.specular * uKs[k];
  specularVariance = varianceOfMean(s.sm);
  if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
}
#else
// Importance sampling, unbiased for the same targets: diffuse (kd/π)∫L cos = kd · E[L] with
// cosine-weighted directions; specular ks · ∫ L p [n·ω > 0] with p the normalized Phong lobe,
// sampled exactly, = ks · E[L [n·ω > 0]].
void diffuseSample(ivec2 px, int i, vec3 n, inout Sums s) {
  vec3 y = environment(cosineHemisphere(uniform2D(px, i, uDiffuseSamples, kSaltDiffuse), n));
  s.diffuse += y;
  momentsAdd(s.dm, y);
}

void specularSample(ivec2 px, int i, vec3 n, vec3 r, int k, inout Sums s) {
  vec3 w = phongLobe(uniform2D(px, i, uSpecularSamples, kSaltSpecular), r, uShininess[k]);
  vec3 y = dot(n, w) > 0.0 ? environment(w) : vec3(0.0);
  if (dot(n, w) > 0.0) s.specular += environment(w);
  momentsAdd(s.sm, y);
}

void finish(Sums s, int k, out vec3 diffuse, out vec3 diffuseVariance, out vec3 specular,
            out vec3 specularVariance) {
  diffuse = s.diffuse * (uKd[k] * uAlbedo[k] / float(uDiffuseSamples));
  specular = s.specular * (uKs[k] / float(uSpecularSamples));
  diffuseVariance = varianceOfMean(s.dm);
  if (diffuseVariance.x >= 0.0) diffuseVariance *= uKd[k] * uAlbedo[k] * uKd[k] * uAlbedo[k];
  specularVariance = varianceOfMean(s.sm);
  if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
}
#endif

void main() {
  ivec2 px = workPixel();
  if (px.x < 0 || any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  if (P.w < 0.0) {
    if (lastChunk()) {
      imageStore(uDiffuse, px, vec4(0.0));
      imageStore(uSpecular, px, vec4(0.0));
      imageStore(uDiffuseVariance, px, vec4(0.0));
      imageStore(uSpecularVariance, px, vec4(0.0));
    }
    return;
  }
  int k = clamp(int(P.w + 0.5), 0, NUM_SURFACES - 1);
  vec3 n = texelFetch(uNormal, px, 0).xyz;
  vec3 v = normalize(uEye - P.xyz);
  vec3 r = 2.0 * n * dot(n, v) - v;  // eq. 4

  // Two loops, not one with a branch: a SIMD rasterizer would run both bodies masked.
  Sums s = loadSums();
  for (int i = uChunkBegin; i < min(uChunkEnd, uDiffuseSamples); ++i) diffuseSample(px, i, n, s);
  for (int i = max(uChunkBegin, uDiffuseSamples); i < uChunkEnd; ++i)
    specularSample(px, i - uDiffuseSamples, n, r, k, s);
  if (lastChunk()) {
    vec3 diffuse, diffuseVariance, specular, specularVariance;
    finish(s, k, diffuse, diffuseVariance, specular, specularVariance);
    imageStore(uDiffuse, px, vec4(diffuse, 1.0));
    imageStore(uSpecular, px, vec4(specular, 1.0));
    imageStore(uDiffuseVariance, px, vec4(diffuseVariance, 1.0));
    imageStore(uSpecularVariance, px, vec4(specularVariance, 1.0));
  } else {
    storeSums(s);
  }
  workCheck();
}
