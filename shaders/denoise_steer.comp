// Denoise, first pass of each à-trous level: the level's luminance variance blurred 3×3 over
// the same surface (SVGF's steering, Schied et al. 2017), what the luminance weights of both
// pixels of a tap divide by.
#include "common/denoise_level.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uSteerOut;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  Guide p = guideAt(px);
  float steer = 0.0, weight = 0.0;
  if (p.id >= 0)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        ivec2 q = px + ivec2(dx, dy);
        if (!inImage(q) || guideAt(q).id != p.id) continue;
        float k = (dx == 0 ? 0.5 : 0.25) * (dy == 0 ? 0.5 : 0.25);
        steer += k * lumaVariance(texelFetch(uVariance, q, 0).rgb);
        weight += k;
      }
  imageStore(uSteerOut, px, vec4(weight > 0.0 ? steer / weight : 0.0, 0.0, 0.0, 0.0));
}
