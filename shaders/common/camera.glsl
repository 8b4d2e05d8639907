// Primary rays of the orbit camera. Pixel (0, 0) is the top-left corner of the image.
uniform ivec2 uImageSize;
uniform vec3 uCamPos;
uniform vec3 uCamForward;
uniform vec3 uCamRight;
uniform vec3 uCamUp;
uniform float uTanHalfFov;
uniform vec2 uPixelJitter;  // sub-pixel offset in [0, 1)², (0.5, 0.5) = pixel centre

struct Ray {
  vec3 o;
  vec3 d;
};

Ray cameraRay(ivec2 px) {
  vec2 uv = (vec2(px) + uPixelJitter) / vec2(uImageSize);
  float aspect = float(uImageSize.x) / float(uImageSize.y);
  float sx = (2.0 * uv.x - 1.0) * uTanHalfFov * aspect;
  float sy = (1.0 - 2.0 * uv.y) * uTanHalfFov;
  Ray r;
  r.o = uCamPos;
  r.d = normalize(uCamForward + sx * uCamRight + sy * uCamUp);
  return r;
}
