// LightCache (nodes/light_cache.h): per grid point x, the order-2 harmonics (common/sh.glsl) of
//   f(ω) = (L_env(ω) T(x → exit along ω), T(x → exit along ω)),
// by a fixed quadrature: N_u spherical-Fibonacci directions (uniform, p_u =
// 1/4π) and, for a map, N_e directions drawn from the environment's own distribution at fixed
// R2 points (common/environment_sampling.glsl, density p_e), combined by the balance heuristic:
//   c_lm = Σ_j f(ω_j) Y_lm(ω_j) / (N_u p_u + N_e p_e(ω_j)).
// The environment directions find a sun the uniform ones would miss; the uniform ones cover the
// sky where the map is dim. Under a map, each row of 8 grid points (one SIMD row of a work group)
// turns the Fibonacci set by its own rotation and shifts the R2 points by its own offset, both
// hashed from the row: with one set for every point the quadrature's error was the same
// everywhere, a bias of the whole layer (the MRI head's scatter mean 27% above the traced way
// out's at 64 directions); turned per row, the errors differ between neighbours and average out
// over the cells a layer reads (about 2% below). Per row rather than per point: rays of one SIMD row
// marching different directions cost 50% more on the CT head (llvmpipe). Deterministic: the same
// directions at a point in every run, so the cache is not a stochastic pass and the executor
// keeps it until its inputs change.
#include "common/volume.glsl"
#include "common/transfer.glsl"
#include "common/environment.glsl"
#include "common/environment_sampling.glsl"
#include "common/sh.glsl"
#include "common/scatter_march.glsl"
#include "common/hash.glsl"
#include "common/r2.glsl"
#define WORK_SLOTS 0
#include "common/work.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
// Read and written: the directions come in chunks (common/work.glsl), each adding to the sums
// the chunk before stored, in the same order as one loop: the same bits at any chunking.
layout(rgba32f, binding = 0) uniform image3D uCache;
// Volume samples taken and rays marched, for the samples-per-ray report.
#include "common/sample_count.glsl"

uniform ivec3 uCacheDims;
uniform int uUniformDirections;
uniform int uEnvironmentDirections;

vec3 fibonacciDirection(int j, int n) {
  float z = 1.0 - (2.0 * float(j) + 1.0) / float(n);
  float r = sqrt(max(0.0, 1.0 - z * z));
  float phi = float(j) * 2.39996322972865;  // the golden angle
  return vec3(r * cos(phi), r * sin(phi), z);
}

// A uniformly distributed rotation from three uniform numbers (Shoemake's unit quaternion).
mat3 rotationFrom(vec3 u) {
  float a = sqrt(1.0 - u.x), b = sqrt(u.x);
  vec4 q = vec4(a * sin(2.0 * kPi * u.y), a * cos(2.0 * kPi * u.y), b * sin(2.0 * kPi * u.z),
                b * cos(2.0 * kPi * u.z));
  float x = q.x, y = q.y, z = q.z, w = q.w;
  return mat3(1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y),
              2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x),
              2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y));
}

void main() {
  ivec2 id = workPixel();
  if (id.x < 0 || id.x >= uCacheDims.x || id.y >= uCacheDims.y * uCacheDims.z) return;
  ivec3 g = ivec3(id.x, id.y % uCacheDims.y, id.y / uCacheDims.y);
  vec3 x = mix(uBoxMin, uBoxMax, vec3(g) / vec3(uCacheDims - 1));
  vec4 c[kShCoeffs];
  for (int k = 0; k < kShCoeffs; ++k)
    c[k] = firstChunk() ? vec4(0.0) : imageLoad(uCache, ivec3(g.xy, g.z + k * uCacheDims.z));
  float nu = float(uUniformDirections), ne = float(uEnvironmentDirections);
  uint h0 = hashU32(uint(id.x / 8) * 1973u ^ hashU32(uint(id.y) * 9277u));  // the row's
  uint h1 = hashU32(h0 ^ 0x9e3779b9u), h2 = hashU32(h1 ^ 0x9e3779b9u);
  // Only under a map: a smooth procedural sky is integrated as well by the one set (the layer's
  // mean the same to 10⁻³ at 64 and 1024 directions), so its cache stays what it was.
  mat3 turn = uEnvironmentDirections > 0
                  ? rotationFrom(vec3(uvec3(h0, h1, h2) >> 8u) * (1.0 / 16777216.0))
                  : mat3(1.0);
  uvec2 shift = uvec2(hashU32(h2 ^ 0x85ebca6bu), hashU32(h2 ^ 0xc2b2ae35u));
  for (int j = uChunkBegin; j < uChunkEnd; ++j) {
    vec3 d;
    float pe = 0.0;
    if (j < uUniformDirections) {
      d = turn * fibonacciDirection(j, uUniformDirections);
      if (uEnvironmentDirections > 0) pe = environmentPdf(d);
    } else {
      // R2 from the row's own start: the same points in every run.
      d = sampleEnvironment(r2Point(shift, uint(j - uUniformDirections)), pe);
    }
    float T = exp(-depthToExit(x, d));
    vec4 f = vec4(environment(d) * T, T) / (nu / (4.0 * kPi) + ne * pe);
    float y[kShCoeffs];
    shBasis(d, y);
    for (int k = 0; k < kShCoeffs; ++k) c[k] += f * y[k];
  }
  for (int k = 0; k < kShCoeffs; ++k)
    imageStore(uCache, ivec3(g.xy, g.z + k * uCacheDims.z), c[k]);
  countSamples(gMarchSamples);
  countRays(uint(uChunkEnd - uChunkBegin));
  workCheck();
}
