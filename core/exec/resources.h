#pragma once
// What flows along links at run time. Resource nodes build these once; passes read them.
// Every payload is immutable once published, so a cached result can be shared safely.
#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cut/cut_geometry.h"
#include "gl/objects.h"
#include "graph/node_decl.h"

namespace strata {

struct Resource {
  virtual ~Resource() = default;
};

// A scalar field in a box in world space. World units: the box's longest side is 1, centred at
// the origin; voxel spacing sets the aspect. Axes are the file's voxel axes (for NIfTI:
// x left→right, y posterior→anterior, z up), and strata's world is Z-up.
struct VolumeResource : Resource {
  std::shared_ptr<gl::Texture>
      texture;  // R16 normalized: (raw − window.lo) / (window.hi − window.lo)
  glm::ivec3 dims{0};
  glm::vec3 spacing{1};  // per voxel, in the file's units (mm)
  glm::vec3 boxMin{0}, boxMax{0};
  double windowLo = 0, windowHi = 1;  // raw values mapped to 0 and 1
  double dataMin = 0, dataMax = 1;    // raw range of the data (finite voxels)
  std::string source;
  // Empty-space skipping: per brick of kBrickSize³ voxels, the smallest and largest texel value
  // any trilinear sample inside the brick can mix (RG32F, normalized like the texture).
  static constexpr int kBrickSize = 8;
  std::shared_ptr<gl::Texture> bricks;
  glm::ivec3 brickDims{0};
  // What Cutaway nodes between the Volume and the reader removed (null: nothing). The passes
  // that march this volume compile the cut in (shaders/common/cut.glsl) only when it is set.
  std::shared_ptr<const cut::CutSet> cut;
  cut::Box box() const { return {glm::dvec3(boxMin), glm::dvec3(boxMax)}; }
  glm::vec3 voxelWorld() const { return (boxMax - boxMin) / glm::vec3(dims); }
  float minVoxelWorld() const {
    const glm::vec3 v = voxelWorld();
    return std::min(v.x, std::min(v.y, v.z));
  }
  double normalize(double raw) const { return (raw - windowLo) / (windowHi - windowLo); }
  // The most steps a straight march takes through the box at `stepVoxels` voxels per step
  // (the shaders' step is that many times the smallest voxel side): the diagonal, plus the
  // jittered start and the step that leaves. What a pass declares as its loop passes per ray.
  int64_t marchSteps(double stepVoxels) const {
    return int64_t(std::ceil(glm::length(boxMax - boxMin) / (stepVoxels * minVoxelWorld()))) + 2;
  }
};

// One cut shape as its node gave it, resolved to world units by the Cutaway that reads it (a
// shape in volume-box fractions needs the volume's box).
struct CutShapeResource : Resource {
  cut::Kind kind = cut::Kind::Plane;
  glm::dvec3 a{0}, b{0};  // plane: point, normal; sphere: centre; box: min, max
  double radius = 0;
  double offset = 0;  // plane: along its normal, in world units
  bool invert = false, inBox = true;
  cut::Shape resolve(const cut::Box& box) const {
    switch (kind) {
      case cut::Kind::Plane: {
        cut::Shape s = cut::plane(a, b, invert, inBox, box);
        s.point += offset * s.normal;
        return s;
      }
      case cut::Kind::Sphere:
        return cut::sphere(a, radius, invert, inBox, box);
      case cut::Kind::Box:
        break;
    }
    return cut::box(a, b, invert, inBox, box);
  }
};

// Opacity (per reference step) and colour over the normalized value, as a 1D RGBA lookup.
struct TransferResource : Resource {
  std::shared_ptr<gl::Texture> lut;  // RGBA32F: rgb colour, a opacity per reference step
  int size = 0;
  float referenceStepVoxels = 1;  // the step the opacity points are given for
};

struct EnvironmentResource : Resource {
  enum class Kind { Uniform, Gradient, Map };
  Kind kind = Kind::Uniform;
  glm::vec3 color{1};  // Uniform radiance
  glm::vec3 zenith{1}, horizon{1}, ground{0};
  std::shared_ptr<gl::Texture> map;  // lat-long RGBA32F, row 0 = zenith
  float intensity = 1;
  float rotationDeg = 0;  // about world Z
  std::string source;
  // Map only: the importance-sampling distribution (nodes/environment_sampling.h), R32F.
  std::shared_ptr<gl::Texture> sampleDensity, sampleMarginal, sampleConditional;
  int sampleCols = 0, sampleRows = 0;
};

struct CameraResource : Resource {
  int width = 0, height = 0;
  glm::vec3 position{0}, target{0}, forward{0, 1, 0}, right{1, 0, 0}, up{0, 0, 1};
  float fovYDeg = 30;
  glm::vec2 jitter{0.5f};  // sub-pixel sample position
};

struct SurfacesResource : Resource {
  enum class Units { Raw, Normalized };
  Units units = Units::Raw;
  std::vector<float> iso, kd, ks, shininess, kt, q, ior;
  std::vector<glm::vec3> color;
  float threshold = 0.1f;  // T in eq. 8
  int count() const { return static_cast<int>(iso.size()); }
};

// FirstHit's G-buffer and the scene it was traced in, so later passes can march further.
struct HitResource : Resource {
  std::shared_ptr<gl::Texture> position;  // xyz world position, w surface index (−1: no hit)
  std::shared_ptr<gl::Texture> normal;    // xyz unit normal facing the viewer, w = 1 on hits
  std::shared_ptr<gl::Texture> depth;     // r: camera-space Z (1e10 where nothing was hit)
  std::shared_ptr<gl::Texture> mask;      // rgb = a = 1 on hits, 0 elsewhere
  std::shared_ptr<gl::Texture> albedo;    // rgb = k_d · colour of the surface hit, a = mask
  std::shared_ptr<gl::Texture> cap;       // rgb = a = 1 where the hit is a cut's capped face
  std::shared_ptr<const VolumeResource> volume;
  std::shared_ptr<const SurfacesResource> surfaces;
  std::shared_ptr<const CameraResource> camera;
  std::vector<float> isoNormalized;  // the surfaces' isovalues in the volume's [0, 1] units
};

struct ImageResource : Resource {
  std::shared_ptr<gl::Texture> texture;  // RGBA32F
  PortType type = PortType::Color;
  // Optional, for estimates: per pixel, rgb = the variance of `texture`'s rgb as an estimate of
  // its expectation (the variance of the mean, not of one sample), negative where unknown;
  // a = the frames of history behind that pixel. A Denoise reads it to steer its filter; where
  // it is absent or unknown it estimates the variance from the neighbourhood instead.
  std::shared_ptr<gl::Texture> variance;
  // The G-buffer the image was computed on (passes that read a hit set it): a Denoise checks
  // that its hit bundle is this one. Weak, so it never keeps FirstHit from reusing textures.
  std::weak_ptr<const HitResource> hit;
  int width() const { return texture ? texture->width() : 0; }
  int height() const { return texture ? texture->height() : 0; }
};

}  // namespace strata
