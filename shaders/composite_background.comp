// Composite background: the environment seen by the camera behind uncovered pixels.
#include "common/camera.glsl"
#include "common/environment.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform image2D uAccum;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 acc = imageLoad(uAccum, px);
  Ray ray = cameraRay(px);
  acc.rgb += (1.0 - clamp(acc.a, 0.0, 1.0)) * environment(ray.d);
  acc.a = 1.0;
  imageStore(uAccum, px, acc);
}
