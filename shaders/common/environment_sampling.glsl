// Sampling the environment itself: a lat-long map by its luminance (ENV_KIND 2, see
// nodes/environment_sampling.h), a procedural sky uniformly over the sphere. Needs
// environment.glsl first (the map's rotation and kPi).
#include "common/sampling.glsl"

#if ENV_KIND == 2
uniform sampler2D uEnvDensity;      // cols × rows: density per steradian of each cell
uniform sampler2D uEnvMarginal;     // (rows + 1) × 1: CDF over rows
uniform sampler2D uEnvConditional;  // (cols + 1) × rows: CDF over the cells of each row
uniform ivec2 uEnvGrid;             // cols, rows

// The largest i in [0, n) with cdf[i] <= u (cdf[0] = 0, cdf[n] = 1).
int findInterval(sampler2D cdf, int row, int n, float u) {
  int lo = 0, hi = n;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (texelFetch(cdf, ivec2(mid, row), 0).r <= u)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}
#endif

// A direction (world, Z-up) drawn in proportion to the light, and its density per steradian.
vec3 sampleEnvironment(vec2 u, out float pdf) {
#if ENV_KIND == 2
  int j = findInterval(uEnvMarginal, 0, uEnvGrid.y, u.x);
  int i = findInterval(uEnvConditional, j, uEnvGrid.x, u.y);
  float m0 = texelFetch(uEnvMarginal, ivec2(j, 0), 0).r;
  float m1 = texelFetch(uEnvMarginal, ivec2(j + 1, 0), 0).r;
  float c0 = texelFetch(uEnvConditional, ivec2(i, j), 0).r;
  float c1 = texelFetch(uEnvConditional, ivec2(i + 1, j), 0).r;
  // What is left of each uniform inside its interval places the direction in the cell,
  // uniformly in solid angle: uniform in azimuth and in cos θ.
  float fv = clamp((u.x - m0) / max(m1 - m0, 1e-20), 0.0, 1.0);
  float fu = clamp((u.y - c0) / max(c1 - c0, 1e-20), 0.0, 1.0);
  float cosT = mix(cos(kPi * float(j) / float(uEnvGrid.y)),
                   cos(kPi * float(j + 1) / float(uEnvGrid.y)), fv);
  float sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
  float uu = (float(i) + fu) / float(uEnvGrid.x);
  float phi = (0.5 - uu) * 2.0 * kPi + uEnvRotation;  // = atan(d.y, d.x), as environment()
  pdf = texelFetch(uEnvDensity, ivec2(i, j), 0).r;
  return vec3(sinT * cos(phi), sinT * sin(phi), cosT);
#else
  pdf = 1.0 / (4.0 * kPi);
  return uniformSphere(u);
#endif
}

// The density sampleEnvironment gives direction d.
float environmentPdf(vec3 d) {
#if ENV_KIND == 2
  float u = fract(0.5 - atan(d.y, d.x) / (2.0 * kPi) + uEnvRotation / (2.0 * kPi));
  float v = acos(clamp(d.z, -1.0, 1.0)) / kPi;
  ivec2 cell = ivec2(min(int(u * float(uEnvGrid.x)), uEnvGrid.x - 1),
                     min(int(v * float(uEnvGrid.y)), uEnvGrid.y - 1));
  return texelFetch(uEnvDensity, cell, 0).r;
#else
  return 1.0 / (4.0 * kPi);
#endif
}
