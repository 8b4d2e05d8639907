// Denoise, last pass: the albedo multiplied back into the filtered layer and its variance.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 4) uniform sampler2D uColor;
layout(binding = 5) uniform sampler2D uVariance;
layout(binding = 6) uniform sampler2D uAlbedo;
layout(binding = 7) uniform sampler2D uLayerVariance;
layout(rgba32f, binding = 0) uniform writeonly image2D uImageOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uVarianceOut;
uniform ivec2 uImageSize;
uniform int uHasAlbedo;
uniform int uHasVariance;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec3 f = vec3(1.0);
  if (uHasAlbedo != 0) {
    vec3 a = texelFetch(uAlbedo, px, 0).rgb;
    f = mix(vec3(1.0), a, greaterThan(a, vec3(1e-3)));
  }
  vec4 c = texelFetch(uColor, px, 0);
  vec3 v = texelFetch(uVariance, px, 0).rgb;
  // The history behind the pixel passes through (1 where the layer does not say).
  float frames = uHasVariance != 0 ? max(texelFetch(uLayerVariance, px, 0).a, 1.0) : 1.0;
  imageStore(uImageOut, px, vec4(c.rgb * f, c.a));
  imageStore(uVarianceOut, px, vec4(v * f * f, frames));
}
