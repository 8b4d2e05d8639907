// Where a pass's random numbers come from, chosen per node (RANDOM_MODE):
//   0 paper        the pre-computed vector texture (random.glsl), as the paper does
//   1 independent  a hashed generator per pixel, sample and frame; no texture
//   2 r2           Roberts' R2 low-discrepancy sequence, Cranley–Patterson rotated per pixel;
//                  frames continue the sequence, so progressive frames stay stratified
// All give two uniforms in [0, 1); paper's vectors are turned into them through the sphere's
// area-preserving map (z and azimuth of a uniform direction are uniform).
#include "common/random.glsl"
#include "common/sampling.glsl"
#include "common/r2.glsl"

uniform uint uSampleSeed;  // the run's seed, not mixed with the frame
uniform int uSampleFrame;  // frames already in the estimate

const float kInv2Pow24 = 1.0 / 16777216.0;

vec2 uniform2D(ivec2 px, int i, int perFrame, uint salt) {
#if RANDOM_MODE == 0
  vec3 d = randomVector(px, i, salt).xyz;
  return vec2(clamp(0.5 * (d.z + 1.0), 0.0, 0.99999994),
              fract(atan(d.y, d.x) * 0.15915494309 + 1.0));
#else
  uint pixel = hashU32(uint(px.x) * 1973u ^ hashU32(uint(px.y) * 9277u ^
                                                     hashU32(uSampleSeed ^ salt * 26699u)));
  uint k = uint(uSampleFrame) * uint(perFrame) + uint(i);
#if RANDOM_MODE == 1
  uint a = hashU32(pixel ^ hashU32(k * 2u + 1u));
  uint b = hashU32(a ^ 0x9E3779B9u);
  return vec2(uvec2(a, b) >> 8u) * kInv2Pow24;
#else
  return r2Point(uvec2(pixel, hashU32(pixel ^ 0x68E31DA4u)), k);
#endif
#endif
}

// A direction uniform on the sphere: the paper's vector itself, or one made from two uniforms.
vec3 sphereSample(ivec2 px, int i, int perFrame, uint salt) {
#if RANDOM_MODE == 0
  return randomVector(px, i, salt).xyz;
#else
  return uniformSphere(uniform2D(px, i, perFrame, salt));
#endif
}
