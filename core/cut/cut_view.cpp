#include "cut/cut_view.h"

#include <algorithm>
#include <cmath>

namespace strata::cut {

bool project(const ViewCamera& cam, const glm::dvec3& p, glm::dvec2& image) {
  const glm::dvec3 v = p - cam.position;
  const double z = glm::dot(v, cam.forward);
  if (!(z > 1e-9)) return false;
  const double aspect = double(cam.width) / double(cam.height);
  const double sx = glm::dot(v, cam.right) / z, sy = glm::dot(v, cam.up) / z;
  image.x = (sx / (cam.tanHalfFov * aspect) + 1) * 0.5 * cam.width;
  image.y = (1 - sy / cam.tanHalfFov) * 0.5 * cam.height;
  return true;
}

namespace {

// The plane's polygon inside the box: its crossings of the box's edges, in order around them.
std::vector<glm::dvec3> planePolygon(const Shape& s, const Box& b) {
  std::vector<glm::dvec3> pts;
  const glm::dvec3 c[2] = {b.min, b.max};
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 4; ++i) {
      glm::dvec3 a, e;
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      a[axis] = b.min[axis];
      e[axis] = b.max[axis];
      a[u] = e[u] = c[i & 1][u];
      a[w] = e[w] = c[i >> 1][w];
      const double da = glm::dot(a - s.point, s.normal), de = glm::dot(e - s.point, s.normal);
      if ((da < 0) == (de < 0) || da == de) continue;
      pts.push_back(a + (e - a) * (da / (da - de)));
    }
  if (pts.size() < 3) return {};
  glm::dvec3 centre(0);
  for (const auto& p : pts) centre += p;
  centre /= double(pts.size());
  const glm::dvec3 ref = std::fabs(s.normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(s.normal, ref)), v = glm::cross(s.normal, u);
  std::sort(pts.begin(), pts.end(), [&](const glm::dvec3& p, const glm::dvec3& q) {
    return std::atan2(glm::dot(p - centre, v), glm::dot(p - centre, u)) <
           std::atan2(glm::dot(q - centre, v), glm::dot(q - centre, u));
  });
  return pts;
}

// The shape's box clipped to the volume's; false when they do not meet.
bool clippedBox(const Shape& s, const Box& b, glm::dvec3& lo, glm::dvec3& hi) {
  lo = glm::max(s.point - s.halfSize, b.min);
  hi = glm::min(s.point + s.halfSize, b.max);
  return lo.x < hi.x && lo.y < hi.y && lo.z < hi.z;
}

}  // namespace

std::vector<Segment> outline(const Shape& s, const Box& volume) {
  std::vector<Segment> out;
  switch (s.kind) {
    case Kind::Plane: {
      const auto poly = planePolygon(s, volume);
      for (size_t i = 0; i < poly.size(); ++i)
        out.push_back({poly[i], poly[(i + 1) % poly.size()]});
      break;
    }
    case Kind::Box: {
      glm::dvec3 lo, hi;
      if (!clippedBox(s, volume, lo, hi)) break;
      const glm::dvec3 c[2] = {lo, hi};
      for (int axis = 0; axis < 3; ++axis)
        for (int i = 0; i < 4; ++i) {
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          glm::dvec3 a, e;
          a[axis] = lo[axis];
          e[axis] = hi[axis];
          a[u] = e[u] = c[i & 1][u];
          a[w] = e[w] = c[i >> 1][w];
          out.push_back({a, e});
        }
      break;
    }
    case Kind::Sphere: {
      const int n = 48;
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        for (int i = 0; i < n; ++i) {
          glm::dvec3 a = s.point, e = s.point;
          const double t0 = 2 * M_PI * i / n, t1 = 2 * M_PI * (i + 1) / n;
          a[u] += s.radius * std::cos(t0);
          a[w] += s.radius * std::sin(t0);
          e[u] += s.radius * std::cos(t1);
          e[w] += s.radius * std::sin(t1);
          out.push_back({a, e});
        }
      }
      break;
    }
  }
  return out;
}

std::string Handle::name() const {
  return component < 0 ? param : param + "." + std::to_string(component);
}

std::vector<Handle> handles(const Shape& s, const Box& volume, bool inBox) {
  std::vector<Handle> out;
  const glm::dvec3 size = volume.max - volume.min;
  switch (s.kind) {
    case Kind::Plane: {
      // At the polygon's centre (where the plane meets the box), moving the offset.
      const auto poly = planePolygon(s, volume);
      if (poly.empty()) break;
      glm::dvec3 centre(0);
      for (const auto& p : poly) centre += p;
      out.push_back({centre / double(poly.size()), s.normal, "offset", -1, 1.0});
      break;
    }
    case Kind::Box: {
      glm::dvec3 lo, hi;
      if (!clippedBox(s, volume, lo, hi)) break;
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          glm::dvec3 at = 0.5 * (lo + hi), dir(0);
          at[axis] = side ? hi[axis] : lo[axis];
          dir[axis] = 1;
          out.push_back({at, dir, side ? "max" : "min", axis, inBox ? 1 / size[axis] : 1.0});
        }
      break;
    }
    case Kind::Sphere: {
      const double longest = std::max(size.x, std::max(size.y, size.z));
      out.push_back({s.point + glm::dvec3(0, 0, s.radius), glm::dvec3(0, 0, 1), "radius", -1,
                     inBox ? 1 / longest : 1.0});
      break;
    }
  }
  return out;
}

double dragDistance(const ViewCamera& cam, const Handle& h, const glm::dvec2& delta) {
  // The direction's image: pixels per world unit, from a step small against the scene.
  const double eps = 1e-3;
  glm::dvec2 a, b;
  if (!project(cam, h.at, a) || !project(cam, h.at + h.direction * eps, b)) return 0;
  const glm::dvec2 s = (b - a) / eps;
  const double len2 = glm::dot(s, s);
  if (len2 < 1e-6) return 0;
  return glm::dot(delta, s) / len2;
}

}  // namespace strata::cut
