// IsoBeauty: the paper's beauty pass (section 6) for the first surface, lit by the environment.
//
// Normalization, per surface k with albedo kd·colour, specular ks, exponent s:
//   diffuse  = (kd/π) ∫_H L(ω) (n·ω) dω, estimated with N uniform hemisphere directions
//              (eq. 6 fold, pdf 1/2π) as  kd · 2/N Σ L(ωi)(n·ωi).  White furnace: = kd.
//   specular = ks · Σ L(ωi) w(ωi) [n·ωi > 0] / Σ w(ωi),  w = (r·ω)^s, ωi focused around the
//              mirror direction r by eqs. 7–10: a lobe-weighted mean of the radiance.
//              White furnace: = ks wherever the lobe lies above the surface.
#include "common/environment.glsl"
#include "common/sample_source.glsl"
#include "common/sampling.glsl"
#include "common/moments.glsl"
#if ESTIMATOR == 2
#include "common/environment_sampling.glsl"
#endif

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

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  if (P.w < 0.0) {
    imageStore(uDiffuse, px, vec4(0.0));
    imageStore(uSpecular, px, vec4(0.0));
    imageStore(uDiffuseVariance, px, vec4(0.0));
    imageStore(uSpecularVariance, px, vec4(0.0));
    return;
  }
  int k = clamp(int(P.w + 0.5), 0, NUM_SURFACES - 1);
  vec3 n = texelFetch(uNormal, px, 0).xyz;
  vec3 v = normalize(uEye - P.xyz);

  vec3 r = 2.0 * n * dot(n, v) - v;  // eq. 4
  vec3 diffuse = vec3(0.0), specular = vec3(0.0);
  vec3 diffuseVariance, specularVariance;
#if ESTIMATOR == 0
  // The paper: uniform sphere directions folded to the hemisphere (eq. 6), focused on the lobe
  // (eqs. 7–10) and weighted by it.
  Moments dm = momentsNone();
  RatioMoments sm = ratioNone();
  for (int i = 0; i < uDiffuseSamples; ++i) {
    vec3 s = sphereSample(px, i, uDiffuseSamples, kSaltDiffuse);
    vec3 d = foldToHemisphere(s, n);
    vec3 y = environment(d) * max(dot(n, d), 0.0);
    diffuse += y;
    momentsAdd(dm, y);
  }
  diffuse *= uKd[k] * uAlbedo[k] * (2.0 / float(uDiffuseSamples));
  vec3 dScale = uKd[k] * uAlbedo[k] * 2.0;
  diffuseVariance = varianceOfMean(dm);
  if (diffuseVariance.x >= 0.0) diffuseVariance *= dScale * dScale;

  vec3 weighted = vec3(0.0);
  float weightSum = 0.0;
  for (int i = 0; i < uSpecularSamples; ++i) {
    vec3 s = sphereSample(px, i, uSpecularSamples, kSaltSpecular);
    vec3 rH = foldToHemisphere(s, r);
    vec3 w = focusDirection(rH, r, uAlpha[k]);
    float lobe = lobeWeight(dot(r, w), uShininess[k]);
    vec3 y = dot(n, w) > 0.0 ? environment(w) : vec3(0.0);
    if (dot(n, w) > 0.0) weighted += environment(w) * lobe;
    weightSum += lobe;
    ratioAdd(sm, lobe, y);
  }
  specular = weightSum > 0.0 ? uKs[k] * weighted / weightSum : vec3(0.0);
  specularVariance = varianceOfRatio(sm, weightSum > 0.0 ? weighted / weightSum : vec3(0.0));
  if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
#elif ESTIMATOR == 2
  // Multiple importance sampling: the first half of the samples from the lobe (cosine /
  // Phong), the rest from the environment's own distribution, combined by the balance
  // heuristic. With n_b and n_e samples per technique each sample adds f / (n_b p_b + n_e p_e),
  // whichever technique drew it; with one sample it is plain importance sampling.
  // Moments: the sum Σ cᵢ is N times the mean of N·cᵢ, and those are treated as N samples
  // (they come from two techniques, so this is the variance of a comparable plain mean).
  {
    Moments m = momentsNone();
    int nb = (uDiffuseSamples + 1) / 2, ne = uDiffuseSamples / 2;
    for (int i = 0; i < uDiffuseSamples; ++i) {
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
        momentsAdd(m, vec3(0.0));
        continue;
      }
      float pb = c / kPi;
      vec3 term = environment(w) * (pb / (float(nb) * pb + float(ne) * pe));
      diffuse += term;
      momentsAdd(m, term * float(uDiffuseSamples));
    }
    diffuse *= uKd[k] * uAlbedo[k];
    diffuseVariance = varianceOfMean(m);
    if (diffuseVariance.x >= 0.0) diffuseVariance *= uKd[k] * uAlbedo[k] * uKd[k] * uAlbedo[k];
  }
  {
    Moments m = momentsNone();
    float s = uShininess[k];
    int nb = (uSpecularSamples + 1) / 2, ne = uSpecularSamples / 2;
    for (int i = 0; i < uSpecularSamples; ++i) {
      vec2 u = uniform2D(px, i, uSpecularSamples, kSaltSpecular);
      float pe;
      vec3 w;
      if (i < nb) {
        w = phongLobe(u, r, s);
        pe = environmentPdf(w);
      } else {
        w = sampleEnvironment(u, pe);
      }
      float rc = dot(r, w);
      if (dot(n, w) <= 0.0 || rc <= 0.0) {
        momentsAdd(m, vec3(0.0));
        continue;
      }
      float pl = (s + 1.0) / (2.0 * kPi) * lobeWeight(rc, s);  // the normalized lobe
      vec3 term = environment(w) * (pl / (float(nb) * pl + float(ne) * pe));
      specular += term;
      momentsAdd(m, term * float(uSpecularSamples));
    }
    specular *= uKs[k];
    specularVariance = varianceOfMean(m);
    if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
  }
#else
  // Importance sampling, unbiased for the same targets: diffuse (kd/π)∫L cos = kd · E[L] with
  // cosine-weighted directions; specular ks · ∫ L p [n·ω > 0] with p the normalized Phong lobe,
  // sampled exactly, = ks · E[L [n·ω > 0]].
  Moments dm = momentsNone(), sm = momentsNone();
  for (int i = 0; i < uDiffuseSamples; ++i) {
    vec3 y = environment(cosineHemisphere(uniform2D(px, i, uDiffuseSamples, kSaltDiffuse), n));
    diffuse += y;
    momentsAdd(dm, y);
  }
  diffuse *= uKd[k] * uAlbedo[k] / float(uDiffuseSamples);
  for (int i = 0; i < uSpecularSamples; ++i) {
    vec3 w = phongLobe(uniform2D(px, i, uSpecularSamples, kSaltSpecular), r, uShininess[k]);
    vec3 y = dot(n, w) > 0.0 ? environment(w) : vec3(0.0);
    if (dot(n, w) > 0.0) specular += environment(w);
    momentsAdd(sm, y);
  }
  specular *= uKs[k] / float(uSpecularSamples);
  diffuseVariance = varianceOfMean(dm);
  if (diffuseVariance.x >= 0.0) diffuseVariance *= uKd[k] * uAlbedo[k] * uKd[k] * uAlbedo[k];
  specularVariance = varianceOfMean(sm);
  if (specularVariance.x >= 0.0) specularVariance *= uKs[k] * uKs[k];
#endif

  imageStore(uDiffuse, px, vec4(diffuse, 1.0));
  imageStore(uSpecular, px, vec4(specular, 1.0));
  imageStore(uDiffuseVariance, px, vec4(diffuseVariance, 1.0));
  imageStore(uSpecularVariance, px, vec4(specularVariance, 1.0));
}
