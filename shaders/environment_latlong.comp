// The environment as every pass sees it (common/environment.glsl), written into a lat-long grid
// in world space: texel (i, j) is the direction θ = π(j + ½)/h from +Z, φ = 2π(i + ½)/w from +X
// towards +Y (nodes/spherical_harmonics.h projects it).
#include "common/environment.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
uniform ivec2 uImageSize;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  float theta = kPi * (float(px.y) + 0.5) / float(uImageSize.y);
  float phi = 2.0 * kPi * (float(px.x) + 0.5) / float(uImageSize.x);
  vec3 d = vec3(sin(theta) * cos(phi), sin(theta) * sin(phi), cos(theta));
  imageStore(uOut, px, vec4(environment(d), 1.0));
}
