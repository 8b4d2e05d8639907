#pragma once
// What the editor draws of a cut and how its handles move it, without GL or ImGui: a cut
// shape's outline inside the volume's box, the camera's projection of it (the same as the
// shaders' primary rays, common/camera.glsl), and the handles that move a plane along its
// normal, a box's faces and a sphere's radius, with the parameter change a drag makes.
#include <glm/glm.hpp>

#include <string>
#include <utility>
#include <vector>

#include "cut/cut_geometry.h"

namespace strata::cut {

struct ViewCamera {
  glm::dvec3 position{0}, forward{0, 1, 0}, right{1, 0, 0}, up{0, 0, 1};
  double tanHalfFov = 0.27;
  int width = 1, height = 1;
};

// Image coordinates of a world point: x right, y down, in pixels of the camera's image (pixel
// (i, j) covers [i, i + 1) × [j, j + 1)); false when the point is not in front of the camera.
bool project(const ViewCamera& cam, const glm::dvec3& p, glm::dvec2& image);

using Segment = std::pair<glm::dvec3, glm::dvec3>;

// The shape's outline inside the volume's box: a plane's polygon, a box's edges (clipped to
// the volume), a sphere's three great circles. Empty where the shape misses the box.
std::vector<Segment> outline(const Shape& s, const Box& volume);

// A point that moves one parameter: `param` (component `component` of a vector, −1 for a
// number) changes by `perWorld` for each world unit the point moves along `direction`.
struct Handle {
  glm::dvec3 at{0}, direction{0};
  std::string param;
  int component = -1;
  double perWorld = 1;
  std::string name() const;  // "offset", "max.2": what the editor marks it as
};

// The handles of a shape as its node gave it (`inBox`: the node's numbers are fractions of the
// volume's box).
std::vector<Handle> handles(const Shape& s, const Box& volume, bool inBox);

// World distance along the handle's direction that a drag of `delta` image pixels asks for:
// the drag's component along the direction's image, per its length (0 when the direction
// points at the camera).
double dragDistance(const ViewCamera& cam, const Handle& h, const glm::dvec2& delta);

}  // namespace strata::cut
