#pragma once
// A double-precision CPU implementation of the shading estimators, for small scenes: the same
// estimators as the shaders (same sampling distributions, same marching step and refinement,
// same trilinear reconstruction of the R16 volume), with its own random numbers. Tests compare
// the GPU's per-pixel means with it inside a confidence bound.
#include <glm/glm.hpp>
#include <vector>

#include "sampling/rng.h"

namespace strata::reference {

// The procedural sphere as the Volume node stores it: 1 − r, windowed by its data range,
// quantized to 16 bits; sampled like GL (texel centres, clamp to edge, trilinear).
class SphereVolume {
 public:
  explicit SphereVolume(int dims);
  double sample(const glm::dvec3& world) const;
  glm::dvec3 gradient(const glm::dvec3& world) const;
  double normalizeRaw(double raw) const { return raw / dataMax_; }
  double voxel() const { return 1.0 / dims_; }
  bool inside(const glm::dvec3& p) const;
  bool exitDistance(const glm::dvec3& o, const glm::dvec3& d, double& tFar) const;

 private:
  double texel(int x, int y, int z) const;
  int dims_;
  double dataMax_ = 1;
  std::vector<double> v_;
};

struct Gradient {  // the gradient sky of the Environment node
  glm::dvec3 zenith{0.45, 0.6, 0.9}, horizon{1.0, 0.95, 0.9}, ground{0.25, 0.22, 0.2};
  glm::dvec3 operator()(const glm::dvec3& d) const;
};

struct Material {
  double kd = 0.8, ks = 0.2, shininess = 20, kt = 0.5, q = 10, alphaSpec = 0, alphaT = 0;
};

// One draw of each estimator at one pixel (random numbers from rng).
glm::dvec3 diffuseEstimate(const glm::dvec3& n, int samples, const Gradient& env, const Material& m,
                           sampling::Pcg32& rng);
glm::dvec3 specularEstimate(const glm::dvec3& n, const glm::dvec3& v, int samples,
                            const Gradient& env, const Material& m, sampling::Pcg32& rng);

// Scatter's estimators (shaders/scatter.comp): the lobe (LOBE: the paper's focused,
// self-normalized one, or the normalized Phong lobe sampled exactly) and the way out (SAMPLER:
// the eq. 6 fold; cosine-weighted; half cosine, half the environment, balance heuristic — the
// gradient sky's environment sampler is uniform on the sphere). With WayOut::Mis the rays that
// miss the second surface are combined by MIS with environment directions, as the shader does.
enum class WayOut { Paper, Cosine, Mis };

struct ScatterScene {
  const SphereVolume* volume;
  Gradient env;
  double isoTo;  // normalized isovalue of the second surface
  double sigma;  // constant extinction, per world unit
  double step;   // world units
  int refine = 8;
  Material first, second;
  bool phongLobe = false;
  double lobeNorm = 1;  // the paper lobe's Z (nodes/paper_lobe.h), for WayOut::Mis
  WayOut wayOut = WayOut::Paper;
};
glm::dvec3 scatterEstimate(const ScatterScene& s, const glm::dvec3& p1, const glm::dvec3& n1,
                           const glm::dvec3& v, int primary, int secondary, sampling::Pcg32& rng);

}  // namespace strata::reference
