#pragma once
// Real spherical harmonics to order 2 (nine coefficients) on the CPU, mirrored by
// shaders/common/sh.glsl: the basis, the band factors of the kernels the scattering layers
// convolve with (Funk–Hecke), and the projection of an environment, which FastScatter's
// prefiltered way out reads (computed once per environment).
#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "exec/gpu_services.h"
#include "exec/resources.h"

namespace strata::nodes::sh {

constexpr int kCoeffs = 9;
using Coeffs = std::array<glm::dvec3, kCoeffs>;  // c_lm = ∫ f(ω) Y_lm(ω) dω, RGB

std::array<double, kCoeffs> basis(const glm::dvec3& d);

// Λ_l = 2π ∫₋₁¹ k(t) P_l(t) dt for l = 0, 1, 2: the clamped cosine max(t, 0) (irradiance:
// π, 2π/3, π/4) and the normalized Phong lobe (q + 1)/2π max(t, 0)^q (1, (q+1)/(q+2), q/(q+3)).
glm::dvec3 cosineBands();
glm::dvec3 phongBands(double q);

// Σ_l Λ_l Σ_m c_lm Y_lm(axis): the function convolved with the kernel, evaluated at `axis`.
glm::dvec3 convolve(const Coeffs& c, const glm::dvec3& axis, const glm::dvec3& bands);

// The direction of texel (i, j) of a w × h lat-long grid in world space (Z up): θ = π(j + ½)/h
// from +Z, φ = 2π(i + ½)/w from +X towards +Y; and the texel's solid angle.
glm::dvec3 latLongDirection(int i, int j, int w, int h);
double latLongSolidAngle(int j, int w, int h);

// Projection of such a grid of radiance (RGBA rows, row 0 at the zenith), each texel weighted
// by its solid angle.
Coeffs projectLatLong(const std::vector<float>& rgba, int w, int h);

// The environment as the shaders see it (environment(): map, rotation, intensity, procedural
// skies), projected: rendered once into a lat-long grid on the GPU (the map's own size, 256 ×
// 128 for a procedural sky) and projected on the CPU in double precision.
Coeffs projectEnvironment(const EnvironmentResource& env, GpuServices& gpu);

// projectEnvironment, kept while the environment is the same resource.
class EnvironmentHarmonics {
 public:
  const Coeffs& get(const std::shared_ptr<const EnvironmentResource>& env, GpuServices& gpu);

 private:
  std::weak_ptr<const EnvironmentResource> env_;
  Coeffs coeffs_{};
};

}  // namespace strata::nodes::sh
