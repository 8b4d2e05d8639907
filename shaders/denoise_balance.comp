// Denoise, balancing one à-trous level (Sinkhorn–Knopp, symmetric form): factors d with
// d_p · Σ_q w(p, q) d_q = 1 at every pixel, so the filter d_p w(p, q) d_q is doubly
// stochastic — every output pixel a weighted mean of its taps (a constant stays constant) and
// every input pixel handing out exactly its own light (the layer's sum stays what it was; a
// plain normalized filter lets the pixels with few similar neighbours, a lit rim, count for
// more). Milanfar 2013 ("Symmetrizing smoothing filters") shows the balanced filter also has
// the lower error. One iteration: d ← sqrt(d / (W d)); from d = 1 the first gives 1/sqrt(Σ w),
// the symmetric normalization, and a few more converge to well under 1%.
#include "common/denoise_level.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uBalanceOut;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  if (guideAt(px).id < 0) {
    imageStore(uBalanceOut, px, vec4(1.0));
    return;
  }
  float sum = 0.0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      ivec2 q;
      float w = levelWeight(px, dx, dy, q);
      if (w > 0.0) sum += w * balanceAt(q);
    }
  imageStore(uBalanceOut, px, vec4(sqrt(balanceAt(px) / sum), 0.0, 0.0, 0.0));
}
