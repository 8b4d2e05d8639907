#pragma once
// The light cache (LightCache node): the environment's light arriving at each point of a coarse
// grid through the volume's attenuation, as order-2 spherical harmonics of
//   ω ↦ (L_env(ω) · T(x → exit along ω), T(x → exit along ω))
// (RGB: the attenuated environment; A: the transmittance alone). It depends on the volume, the
// transfer function and the environment, never on the camera, so the executor keeps it across
// orbits, gains and passes. Scatter and FastScatter read their diffuse way out from it (the
// irradiance about the second surface's normal), Transmission its lobe-convolved light.
#include <glm/glm.hpp>
#include <memory>

#include "exec/resources.h"

namespace strata::nodes {

constexpr int kUnitLightCache = 4;  // a pass-specific unit (shader_bindings.h)

struct LightCacheResource : Resource {
  // RGBA32F, dims.x × dims.y × (dims.z · 9): coefficient k in z-slab k (common/light_cache.glsl).
  std::shared_ptr<gl::Texture> coefficients;
  glm::ivec3 dims{0};  // grid points, on the box's corners and edges
  int directions = 0;
  float stepVoxels = 0;
  // What it was built from: a pass that reads another volume, transfer function or environment
  // must not use it (checked when the graph compiles, and again here at run time).
  std::shared_ptr<const VolumeResource> volume;
  std::shared_ptr<const TransferResource> transfer;
  std::shared_ptr<const EnvironmentResource> environment;
};

// Grid points per axis for `resolution` points along the box's longest side (at least 2 each).
glm::ivec3 lightCacheDims(const VolumeResource& v, int resolution);

// common/light_cache.glsl's uniforms.
void bindLightCache(GLuint program, const LightCacheResource& cache);

}  // namespace strata::nodes
