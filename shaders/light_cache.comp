// LightCache (nodes/light_cache.h): per grid point x, the order-2 harmonics (common/sh.glsl) of
//   f(ω) = (L_env(ω) T(x → exit along ω), T(x → exit along ω)),
// by one fixed quadrature for every point: N_u spherical-Fibonacci directions (uniform, p_u =
// 1/4π) and, for a map, N_e directions drawn from the environment's own distribution at fixed
// R2 points (common/environment_sampling.glsl, density p_e), combined by the balance heuristic:
//   c_lm = Σ_j f(ω_j) Y_lm(ω_j) / (N_u p_u + N_e p_e(ω_j)).
// The environment directions find a sun the uniform ones would miss; the uniform ones cover the
// sky where the map is dim. Deterministic: the same directions at every point and in every run,
// so the cache is not a stochastic pass and the executor keeps it until its inputs change.
#include "common/volume.glsl"
#include "common/transfer.glsl"
#include "common/environment.glsl"
#include "common/environment_sampling.glsl"
#include "common/sh.glsl"
#include "common/scatter_march.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image3D uCache;
// Volume samples taken and rays marched, for the samples-per-ray report.
layout(std430, binding = 0) buffer SampleCount { uint uSamples; uint uRaysCast; };

uniform ivec3 uCacheDims;
uniform int uUniformDirections;
uniform int uEnvironmentDirections;

vec3 fibonacciDirection(int j, int n) {
  float z = 1.0 - (2.0 * float(j) + 1.0) / float(n);
  float r = sqrt(max(0.0, 1.0 - z * z));
  float phi = float(j) * 2.39996322972865;  // the golden angle
  return vec3(r * cos(phi), r * sin(phi), z);
}

void main() {
  ivec2 id = ivec2(gl_GlobalInvocationID.xy);
  if (id.x >= uCacheDims.x || id.y >= uCacheDims.y * uCacheDims.z) return;
  ivec3 g = ivec3(id.x, id.y % uCacheDims.y, id.y / uCacheDims.y);
  vec3 x = mix(uBoxMin, uBoxMax, vec3(g) / vec3(uCacheDims - 1));
  vec4 c[kShCoeffs];
  for (int k = 0; k < kShCoeffs; ++k) c[k] = vec4(0.0);
  float nu = float(uUniformDirections), ne = float(uEnvironmentDirections);
  for (int j = 0; j < uUniformDirections + uEnvironmentDirections; ++j) {
    vec3 d;
    float pe = 0.0;
    if (j < uUniformDirections) {
      d = fibonacciDirection(j, uUniformDirections);
      if (uEnvironmentDirections > 0) pe = environmentPdf(d);
    } else {
      // R2 in fixed point from a fixed start: the same points in every run.
      uvec2 r2 = uvec2(2147483648u) + uint(j - uUniformDirections) * uvec2(3242174889u, 2447445414u);
      d = sampleEnvironment(vec2(r2 >> 8u) * (1.0 / 16777216.0), pe);
    }
    float T = exp(-depthToExit(x, d));
    vec4 f = vec4(environment(d) * T, T) / (nu / (4.0 * kPi) + ne * pe);
    float y[kShCoeffs];
    shBasis(d, y);
    for (int k = 0; k < kShCoeffs; ++k) c[k] += f * y[k];
  }
  for (int k = 0; k < kShCoeffs; ++k)
    imageStore(uCache, ivec3(g.xy, g.z + k * uCacheDims.z), c[k]);
  atomicAdd(uSamples, gMarchSamples);
  atomicAdd(uRaysCast, uint(uUniformDirections + uEnvironmentDirections));
}
