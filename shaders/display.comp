// The editor's viewport: any port's texels as 8-bit sRGB for ImGui to draw.
//   mode 0 colour (RGB radiance × 2^exposure over a checkerboard where coverage is partial)
//   mode 1 scalar (R as grey)   mode 2 depth (R through uDepthRange)   mode 3 normal (xyz → rgb)
// NaN and Inf show as magenta, so a broken pass is visible rather than black.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uSource;
layout(rgba8, binding = 0) writeonly uniform image2D uDisplay;
uniform ivec2 uImageSize;
uniform int uMode;
uniform float uScale;  // 2^exposure
uniform vec2 uDepthRange;

vec3 encodeSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 v = texelFetch(uSource, px, 0);
  vec3 rgb;
  float checker = ((px.x / 8 + px.y / 8) % 2 == 0) ? 0.18 : 0.24;
  if (uMode == 0) {
    float a = clamp(v.a, 0.0, 1.0);
    rgb = encodeSrgb(v.rgb * uScale) + (1.0 - a) * checker;
  } else if (uMode == 1) {
    rgb = encodeSrgb(vec3(v.r * uScale));
  } else if (uMode == 2) {
    float t = (v.r - uDepthRange.x) / max(uDepthRange.y - uDepthRange.x, 1e-6);
    rgb = v.r > 1e9 ? vec3(checker) : vec3(1.0 - clamp(t, 0.0, 1.0));
  } else {
    rgb = v.w > 0.0 ? v.xyz * 0.5 + 0.5 : vec3(checker);
  }
  if (any(isnan(v)) || any(isinf(v))) rgb = vec3(1.0, 0.0, 1.0);
  imageStore(uDisplay, px, vec4(rgb, 1.0));
}
