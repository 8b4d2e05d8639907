// Progressive accumulation: a compensated (Kahan) running sum of frames, so the mean keeps
// float precision at 10^5 frames and beyond; beside it the frame count, Welford's M2 of the
// frame values and the sum of the frames' own variances, so the mean is published with the
// variance of itself as an estimate (core/exec/accumulator.h states the formulas).
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform image2D uSum;
layout(rgba32f, binding = 1) uniform image2D uCompensation;
layout(rgba32f, binding = 2) uniform image2D uMoments;  // rgb: M2 of the frames, a: frame count
layout(rgba32f, binding = 3) uniform image2D uWithin;   // rgb: Σ frame variances, a: how many
layout(rgba32f, binding = 4) uniform writeonly image2D uMean;
layout(rgba32f, binding = 5) uniform writeonly image2D uVariance;
layout(binding = 1) uniform sampler2D uFrame;
layout(binding = 2) uniform sampler2D uFrameVariance;
uniform ivec2 uImageSize;
uniform int uReset;
uniform int uHasFrameVariance;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 x = texelFetch(uFrame, px, 0);
  bool reset = uReset != 0;
  vec4 sum = reset ? vec4(0.0) : imageLoad(uSum, px);
  vec4 c = reset ? vec4(0.0) : imageLoad(uCompensation, px);
  vec4 moments = reset ? vec4(0.0) : imageLoad(uMoments, px);
  vec4 within = reset ? vec4(0.0) : imageLoad(uWithin, px);
  float n = moments.a;
  vec3 mean = n > 0.0 ? (sum.rgb - c.rgb) / n : x.rgb;
  // Kahan: y carries what the last addition lost; `precise` keeps the compiler from folding it.
  precise vec4 y = x - c;
  precise vec4 t = sum + y;
  precise vec4 lost = (t - sum) - y;
  float n1 = n + 1.0;
  vec4 mean1 = (t - lost) / n1;
  // Welford's update of the frames' M2.
  vec3 m2 = moments.rgb + max((x.rgb - mean) * (x.rgb - mean1.rgb), vec3(0.0));
  if (uHasFrameVariance != 0) {
    vec3 v = texelFetch(uFrameVariance, px, 0).rgb;
    if (all(greaterThanEqual(v, vec3(0.0)))) within += vec4(v, 1.0);
  }
  vec3 variance = vec3(-1.0);
  if (within.a > 0.0)
    variance = within.rgb / (within.a * n1);
  else if (n1 >= 4.0)  // fewer frames say too little about their spread (SVGF's rule, too)
    variance = m2 / (n1 * (n1 - 1.0));
  imageStore(uSum, px, t);
  imageStore(uCompensation, px, lost);
  imageStore(uMoments, px, vec4(m2, n1));
  imageStore(uWithin, px, within);
  imageStore(uMean, px, mean1);
  imageStore(uVariance, px, vec4(variance, n1));
}
