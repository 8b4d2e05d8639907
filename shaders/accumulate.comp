// Progressive accumulation: a compensated (Kahan) running sum of frames, so the mean keeps
// float precision at 10^5 frames and beyond, and the mean written out for readers.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform image2D uSum;
layout(rgba32f, binding = 1) uniform image2D uCompensation;
layout(rgba32f, binding = 2) uniform writeonly image2D uMean;
layout(binding = 1) uniform sampler2D uFrame;
uniform ivec2 uImageSize;
uniform int uReset;
uniform float uInvCount;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 x = texelFetch(uFrame, px, 0);
  vec4 sum = uReset != 0 ? vec4(0.0) : imageLoad(uSum, px);
  vec4 c = uReset != 0 ? vec4(0.0) : imageLoad(uCompensation, px);
  // Kahan: y carries what the last addition lost; `precise` keeps the compiler from folding it.
  precise vec4 y = x - c;
  precise vec4 t = sum + y;
  precise vec4 lost = (t - sum) - y;
  imageStore(uSum, px, t);
  imageStore(uCompensation, px, lost);
  imageStore(uMean, px, t * uInvCount);
}
