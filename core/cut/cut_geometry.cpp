#include "cut/cut_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace strata::cut {

namespace {

// Exact signed distance to a box's surface, positive outside.
double boxSurfaceDistance(const glm::dvec3& p, const glm::dvec3& c, const glm::dvec3& h) {
  const glm::dvec3 q = glm::abs(p - c) - h;
  const double outside = glm::length(glm::max(q, glm::dvec3(0)));
  const double inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
  return outside + inside;
}

std::string formatVec(const glm::dvec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%g, %g, %g]", v.x, v.y, v.z);
  return buf;
}

}  // namespace

double distance(const Shape& s, const glm::dvec3& p) {
  double d = 0;
  switch (s.kind) {
    case Kind::Plane:
      d = -glm::dot(p - s.point, s.normal);
      break;
    case Kind::Sphere:
      d = glm::length(p - s.point) - s.radius;
      break;
    case Kind::Box:
      d = -boxSurfaceDistance(p, s.point, s.halfSize);
      break;
  }
  return s.invert ? -d : d;
}

double groupDistance(const Group& g, const glm::dvec3& p) {
  if (g.shapes.empty()) return kNone;
  double d = distance(g.shapes[0], p);
  for (size_t i = 1; i < g.shapes.size(); ++i) {
    const double di = distance(g.shapes[i], p);
    d = g.combine == Combine::Union ? std::min(d, di) : std::max(d, di);
  }
  return d;
}

bool CutSet::perSurface() const {
  return std::any_of(groups.begin(), groups.end(),
                     [](const Group& g) { return g.surfaces != ~0u; });
}
bool CutSet::anyPhysical() const {
  return std::any_of(groups.begin(), groups.end(), [](const Group& g) { return g.physical; });
}
bool CutSet::anyCaps() const {
  return std::any_of(groups.begin(), groups.end(), [](const Group& g) { return g.caps; });
}

double surfaceDistance(const CutSet& c, const glm::dvec3& p, int k, View v, int* group) {
  double best = kNone;
  if (group) *group = -1;
  for (size_t i = 0; i < c.groups.size(); ++i) {
    const Group& g = c.groups[i];
    if (!(g.surfaces >> k & 1u) || (v == View::Light && !g.physical)) continue;
    const double d = groupDistance(g, p);
    if (d < best) {
      best = d;
      if (group) *group = int(i);
    }
  }
  return best;
}

int materialOf(const std::vector<float>& iso, double value) {
  int best = -1, lowest = -1;
  for (int k = 0; k < int(iso.size()); ++k) {
    if (iso[k] < value && (best < 0 || iso[k] > iso[best])) best = k;
    if (lowest < 0 || iso[k] < iso[lowest]) lowest = k;
  }
  return best >= 0 ? best : lowest;
}

bool removesMaterial(const CutSet& c, const glm::dvec3& p, double value, View v) {
  const int k = c.iso.empty() ? 0 : materialOf(c.iso, value);
  return surfaceDistance(c, p, k, v) < 0;
}

std::string checkPlaneNormal(const glm::dvec3& n) {
  const double len = glm::length(n);
  if (!(len > 1e-12) || !std::isfinite(len))
    return "the normal " + formatVec(n) +
           " has no direction: give a nonzero vector, such as [0, 0, 1] (removes what lies above)";
  return "";
}

std::string checkBox(const glm::dvec3& lo, const glm::dvec3& hi) {
  for (int a = 0; a < 3; ++a)
    if (!(lo[a] < hi[a]))
      return "the box " + formatVec(lo) + " to " + formatVec(hi) + " is " +
             (lo[a] == hi[a] ? "empty" : "inside out") + " along " + "xyz"[a] +
             ": 'min' must be below 'max' on every axis";
  return "";
}

std::string checkRadius(double r) {
  if (!(r > 0) || !std::isfinite(r)) return "the radius must be a positive number";
  return "";
}

Shape plane(const glm::dvec3& point, const glm::dvec3& normal, bool invert, bool inBox,
            const Box& box) {
  Shape s;
  s.kind = Kind::Plane;
  s.invert = invert;
  const glm::dvec3 size = box.max - box.min;
  s.point = inBox ? box.toWorld(point) : point;
  // A normal in box fractions turns with the box's aspect: the inverse transpose of the scale.
  s.normal = glm::normalize(inBox ? normal / size : normal);
  return s;
}

Shape sphere(const glm::dvec3& centre, double radius, bool invert, bool inBox, const Box& box) {
  Shape s;
  s.kind = Kind::Sphere;
  s.invert = invert;
  const glm::dvec3 size = box.max - box.min;
  s.point = inBox ? box.toWorld(centre) : centre;
  // In the box, the radius is a fraction of its longest side (a sphere stays a sphere).
  s.radius = inBox ? radius * std::max(size.x, std::max(size.y, size.z)) : radius;
  return s;
}

Shape box(const glm::dvec3& lo, const glm::dvec3& hi, bool invert, bool inBox, const Box& b) {
  Shape s;
  s.kind = Kind::Box;
  s.invert = invert;
  const glm::dvec3 wlo = inBox ? b.toWorld(lo) : lo, whi = inBox ? b.toWorld(hi) : hi;
  s.point = 0.5 * (wlo + whi);
  s.halfSize = 0.5 * (whi - wlo);
  return s;
}

}  // namespace strata::cut
