#pragma once
// Cut-aways as signed distances: each shape gives d(p) < 0 where it removes material, and
// |d| never exceeds the distance to the shape's boundary (an exact or bounding distance, so a
// ball of radius r around p with d(p) < −r is wholly removed). Union and intersection of the
// removed regions are min and max of the distances, which keeps that bound. No GL: the
// shaders' shaders/common/cut.glsl computes the same functions, and tests check both.
#include <glm/glm.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace strata::cut {

constexpr double kNone = std::numeric_limits<double>::infinity();  // removes nothing

enum class Kind { Plane, Sphere, Box };

// One shape in world units. A plane removes the half-space its normal points into; a sphere
// removes its inside; a box keeps its inside (a crop). `invert` swaps kept and removed: an
// inverted box removes a corner or an octant, an inverted sphere keeps a ball.
struct Shape {
  Kind kind = Kind::Plane;
  glm::dvec3 point{0};         // plane: a point on it; sphere, box: the centre
  glm::dvec3 normal{0, 0, 1};  // plane: unit normal
  glm::dvec3 halfSize{0};      // box: half extents
  double radius = 0;           // sphere
  bool invert = false;
};

double distance(const Shape& s, const glm::dvec3& p);

enum class Combine { Union, Intersection };  // of the removed regions

// A Cutaway node's shapes, combined one way, applied to some surfaces. `physical`: light rays
// see the removal too; otherwise only the camera's rays do. `caps`: the cut face of what
// remains is a surface.
struct Group {
  std::vector<Shape> shapes;
  Combine combine = Combine::Union;
  uint32_t surfaces = ~0u;  // bit k: cuts surface k
  bool physical = true;
  bool caps = true;
};

double groupDistance(const Group& g, const glm::dvec3& p);

// Every Cutaway on the way from the Volume to a pass, in order, and the isovalues (normalized,
// as FirstHit's) that tell which surface's material a value is.
struct CutSet {
  std::vector<Group> groups;
  std::vector<float> iso;
  bool perSurface() const;  // some group cuts only some surfaces
  bool anyPhysical() const;
  bool anyCaps() const;
};

enum class View { Camera, Light };  // whose rays ask: light rays see only physical groups

// The distance for surface k: the union (min) over the groups that cut it and that the view
// sees; kNone where none does. `group` (optional) gets the index of the closest group.
double surfaceDistance(const CutSet& c, const glm::dvec3& p, int k, View v, int* group = nullptr);

// Whose material a value is: the surface with the largest isovalue below it, or, below every
// isovalue, the surface with the smallest (the air around it is cut with that surface).
int materialOf(const std::vector<float>& iso, double value);

// True where the material at p (of value `value`) is removed for the view's rays.
bool removesMaterial(const CutSet& c, const glm::dvec3& p, double value, View v);

// Volume-box coordinates: the box's [0, 1]³ to world units, for shapes given in the box.
struct Box {
  glm::dvec3 min{-0.5}, max{0.5};
  glm::dvec3 toWorld(const glm::dvec3& u) const { return min + u * (max - min); }
};

// Checks of a shape's own numbers; empty when valid, else what is wrong and what would be valid.
std::string checkPlaneNormal(const glm::dvec3& n);
std::string checkBox(const glm::dvec3& lo, const glm::dvec3& hi);
std::string checkRadius(double r);

// Shapes from their parameters, in world units (`inBox`: the numbers are fractions of `box`).
Shape plane(const glm::dvec3& point, const glm::dvec3& normal, bool invert, bool inBox,
            const Box& box);
Shape sphere(const glm::dvec3& centre, double radius, bool invert, bool inBox, const Box& box);
Shape box(const glm::dvec3& lo, const glm::dvec3& hi, bool invert, bool inBox, const Box& box);

}  // namespace strata::cut
