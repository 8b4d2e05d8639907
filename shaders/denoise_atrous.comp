// Denoise, one à-trous level (Dammertz et al. 2010): the 5×5 B3-spline kernel with holes of
// uStep pixels, each tap weighted by the geometry, by luminance against both pixels' variance
// (the level's weights: common/denoise_level.glsl) and by the balancing factor of its source
// pixel
// (denoise_balance.comp), normalized, so the level is a weighted mean at every pixel that
// keeps the layer's sum. The variance goes along with the colour: Var = Σ w² Var_q / (Σ w)² (as
// if the taps' errors were independent, which after the first level they are not: the
// filter's own estimate).
#include "common/denoise_level.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uColorOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uVarianceOut;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 cp = texelFetch(uColor, px, 0);
  if (guideAt(px).id < 0) {
    imageStore(uColorOut, px, cp);
    imageStore(uVarianceOut, px, vec4(texelFetch(uVariance, px, 0).rgb, 0.0));
    return;
  }
  vec3 sum = vec3(0.0), variance = vec3(0.0);
  float weight = 0.0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      ivec2 q;
      float w = levelWeight(px, dx, dy, q);
      if (w <= 0.0) continue;
      w *= balanceAt(q);
      sum += w * texelFetch(uColor, q, 0).rgb;
      variance += w * w * texelFetch(uVariance, q, 0).rgb;
      weight += w;
    }
  imageStore(uColorOut, px, vec4(sum / weight, cp.a));
  imageStore(uVarianceOut, px, vec4(variance / (weight * weight), 0.0));
}
