// The scalar field: a 3D texture in a world-space box, sampled trilinearly; with CUT_SHAPES > 0
// (a Cutaway upstream), the cut's distances too (common/cut.glsl).
uniform sampler3D uVolume;
uniform vec3 uBoxMin;
uniform vec3 uBoxMax;
uniform ivec3 uDims;

vec3 toTexture(vec3 p) { return (p - uBoxMin) / (uBoxMax - uBoxMin); }

float sampleVolume(vec3 p) { return textureLod(uVolume, toTexture(p), 0.0).r; }

// Ray–box slab test; returns false when the ray misses the box.
bool intersectBox(vec3 o, vec3 d, out float tNear, out float tFar) {
  vec3 inv = 1.0 / d;  // ±inf on axis-parallel rays is what the slab test wants
  vec3 t0 = (uBoxMin - o) * inv;
  vec3 t1 = (uBoxMax - o) * inv;
  vec3 lo = min(t0, t1);
  vec3 hi = max(t0, t1);
  tNear = max(max(lo.x, lo.y), lo.z);
  tFar = min(min(hi.x, hi.y), hi.z);
  return tFar > max(tNear, 0.0);
}

// Central differences one voxel apart, in world units (spacing respected).
vec3 volumeGradient(vec3 p) {
  vec3 u = toTexture(p);
  vec3 h = 1.0 / vec3(uDims);
  float dx = textureLod(uVolume, u + vec3(h.x, 0, 0), 0.0).r - textureLod(uVolume, u - vec3(h.x, 0, 0), 0.0).r;
  float dy = textureLod(uVolume, u + vec3(0, h.y, 0), 0.0).r - textureLod(uVolume, u - vec3(0, h.y, 0), 0.0).r;
  float dz = textureLod(uVolume, u + vec3(0, 0, h.z), 0.0).r - textureLod(uVolume, u - vec3(0, 0, h.z), 0.0).r;
  vec3 voxel = (uBoxMax - uBoxMin) / vec3(uDims);
  return vec3(dx, dy, dz) / (2.0 * voxel);
}

#ifndef CUT_SHAPES
#define CUT_SHAPES 0
#endif
#if CUT_SHAPES > 0
#include "common/cut.glsl"
#endif
