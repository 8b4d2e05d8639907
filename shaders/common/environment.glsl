// Radiance arriving from direction d (world, Z-up). ENV_KIND: 0 uniform, 1 gradient, 2 map.
uniform float uEnvIntensity;
#if ENV_KIND == 0
uniform vec3 uEnvColor;
#elif ENV_KIND == 1
uniform vec3 uEnvZenith;
uniform vec3 uEnvHorizon;
uniform vec3 uEnvGround;
#else
uniform sampler2D uEnvMap;  // lat-long, row 0 = zenith
uniform float uEnvRotation;  // radians about Z
#endif

const float kPi = 3.14159265358979;

vec3 environment(vec3 d) {
#if ENV_KIND == 0
  return uEnvColor * uEnvIntensity;
#elif ENV_KIND == 1
  float t = clamp(d.z, -1.0, 1.0);
  vec3 c = t >= 0.0 ? mix(uEnvHorizon, uEnvZenith, sqrt(t)) : mix(uEnvHorizon, uEnvGround, sqrt(-t));
  return c * uEnvIntensity;
#else
  // Blender's equirectangular convention (Cycles' direction_to_equirectangular), so the same
  // .exr lights a scene the same way in both: the map's centre column looks along +X, u
  // grows towards −Y, row 0 is the zenith; `rotate` turns the map counter-clockwise about +Z.
  float u = 0.5 - atan(d.y, d.x) / (2.0 * kPi) + uEnvRotation / (2.0 * kPi);
  float v = acos(clamp(d.z, -1.0, 1.0)) / kPi;
  return textureLod(uEnvMap, vec2(u, v), 0.0).rgb * uEnvIntensity;
#endif
}
