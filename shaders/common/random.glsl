// The paper's random directions (section 5): pre-computed unit vectors, uniform on the sphere,
// stored in a 3D texture and read through randomized texture coordinates.
uniform sampler3D uRandom;  // RANDOM_SIZE³, xyz = direction, w = uniform number
uniform uint uRandomSeed;   // seed and frame, mixed on the host

#include "common/hash.glsl"

// Sample i of stream `salt` at pixel px. Each pixel starts at its own random texel; successive
// samples walk along z, so one pixel's samples are distinct texels.
vec4 randomVector(ivec2 px, int i, uint salt) {
  uint h = hashU32(uint(px.x) * 1973u ^ hashU32(uint(px.y) * 9277u ^ hashU32(uRandomSeed ^ salt * 26699u)));
  ivec3 base = ivec3(h & 63u, (h >> 6) & 63u, (h >> 12) & 63u);
  int layer = i / RANDOM_SIZE;
  ivec3 t = base + ivec3(layer * 37, layer * 53, i);
  return texelFetch(uRandom, t & ivec3(RANDOM_SIZE - 1), 0);
}
