// Reading the light cache (nodes/light_cache.h): per grid point, the order-2 spherical harmonics
// (common/sh.glsl) of ω ↦ (L_env(ω) T(x → exit along ω), T(x → exit along ω)): RGB the
// attenuated environment, A the transmittance alone. The grid's points sit on the volume box's
// corners and edges (node-centred), and the nine coefficients are stacked along z in one 3D
// texture, each in its own slab of uCacheDims.z texels; reads stay between the texel centres of
// their slab, so trilinear filtering never mixes two coefficients. Needs volume.glsl, sh.glsl.
uniform sampler3D uLightCache;
uniform ivec3 uCacheDims;  // grid points along x, y, z

void lightCacheAt(vec3 p, out vec4 c[kShCoeffs]) {
  vec3 f = clamp(toTexture(p), 0.0, 1.0) * vec3(uCacheDims - 1) + 0.5;
  vec3 size = vec3(uCacheDims.x, uCacheDims.y, uCacheDims.z * kShCoeffs);
  for (int k = 0; k < kShCoeffs; ++k)
    c[k] = textureLod(uLightCache, vec3(f.xy, f.z + float(k * uCacheDims.z)) / size, 0.0);
}

// The light the cache has for point p convolved with a kernel of band factors `band` about axis
// a (sh.glsl): RGB radiance, A transmittance. Order 2 rings around a sharp light: never below 0.
vec4 lightCacheConvolved(vec3 p, vec3 a, vec3 band) {
  vec4 c[kShCoeffs];
  lightCacheAt(p, c);
  return max(shConvolve(c, a, band), vec4(0.0));
}
