#pragma once
// A camera track of whole poses (`cam.pose` in a graph's animation): the orbit camera's
// azimuth, elevation, distance and target at each key, interpolated as Inviwo's camera
// animation does: the view direction on the sphere by slerp (a path around the head never cuts
// through it, and turns at a steady rate), the distance and the target by curves with the keys'
// interpolation (auto-clamped Bézier by default, which never overshoots: the camera never comes
// closer than the nearest key). GL-free.
#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "anim/curve.h"

namespace strata::anim {

struct OrbitPose {
  double azimuth = 0, elevation = 0, distance = 2.4;  // degrees, degrees, world units
  glm::dvec3 target{0};
  // From the target towards the camera, unit (nodes/camera.cpp's convention: azimuth 0 looks
  // from +Y, 90 from +X).
  glm::dvec3 direction() const;
  glm::dvec3 position() const { return target + distance * direction(); }
  // The pose of a camera at `position` looking at `target`.
  static OrbitPose lookAt(const glm::dvec3& position, const glm::dvec3& target);
};

struct PoseKey {
  double frame = 0;
  OrbitPose pose;
  Interp interp = Interp::Bezier;  // of the distance and target from this key to the next
  Ease ease = Ease::None;          // of the whole segment's time, direction included
};

class CameraPath {
 public:
  // "" when the keys make a path, else what is wrong: frames not increasing, a distance that is
  // not positive, two consecutive keys looking from opposite sides (no one great circle).
  static std::string check(const std::vector<PoseKey>& keys);
  explicit CameraPath(std::vector<PoseKey> keys);  // throws strata::Error with check()'s message

  // The pose at any frame: the first key's before it, the last's after. The azimuth comes out
  // continuous along the path (near the keys' own values, not wrapped to ±180).
  OrbitPose at(double frame) const;
  const std::vector<PoseKey>& keys() const { return keys_; }
  const Curve& distance() const { return distance_; }

 private:
  std::vector<PoseKey> keys_;
  Curve distance_;
  std::vector<Curve> target_;  // x, y, z
};

}  // namespace strata::anim
