// What the editor draws of a cut, without GL (core/cut/cut_view): the projection against the
// shaders' primary ray, outlines and handles against hand-built geometry, and drags.
#include <gtest/gtest.h>

#include <cmath>

#include "cut/cut_view.h"

using namespace strata;
using glm::dvec2;
using glm::dvec3;

namespace {

// The orbit camera at azimuth 30, elevation 20, distance 1.6 (nodes/camera.cpp), 64 x 48.
cut::ViewCamera camera() {
  cut::ViewCamera c;
  const double az = glm::radians(30.0), el = glm::radians(20.0);
  c.position = 1.6 * dvec3(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
  c.forward = glm::normalize(-c.position);
  c.right = glm::normalize(glm::cross(c.forward, dvec3(0, 0, 1)));
  c.up = glm::cross(c.right, c.forward);
  c.tanHalfFov = std::tan(glm::radians(30.0) / 2);
  c.width = 64;
  c.height = 48;
  return c;
}

const cut::Box kUnit{dvec3(-0.5), dvec3(0.5)};

TEST(CutView, AProjectedPointLandsOnThePixelWhoseRayMeetsIt) {
  const cut::ViewCamera c = camera();
  for (auto [px, py] : {std::pair{10, 7}, std::pair{40, 30}, std::pair{63, 0}}) {
    // common/camera.glsl's ray through pixel (px, py)'s centre, written out.
    const double aspect = 64.0 / 48.0;
    const double sx = (2.0 * (px + 0.5) / 64 - 1) * c.tanHalfFov * aspect;
    const double sy = (1.0 - 2.0 * (py + 0.5) / 48) * c.tanHalfFov;
    const dvec3 d = glm::normalize(c.forward + sx * c.right + sy * c.up);
    dvec2 at;
    ASSERT_TRUE(cut::project(c, c.position + 1.3 * d, at));
    EXPECT_NEAR(at.x, px + 0.5, 1e-9);
    EXPECT_NEAR(at.y, py + 0.5, 1e-9);
  }
  dvec2 at;
  EXPECT_FALSE(cut::project(c, c.position - c.forward, at));  // behind the camera
}

TEST(CutView, APlanesOutlineIsItsSectionOfTheBox) {
  // z = 0.1 through the unit box: the square of side 1 at that height, four edges in order.
  const cut::Shape s = cut::plane(dvec3(0, 0, 0.1), dvec3(0, 0, 1), false, false, kUnit);
  const auto seg = cut::outline(s, kUnit);
  ASSERT_EQ(seg.size(), 4u);
  double length = 0;
  for (size_t i = 0; i < seg.size(); ++i) {
    EXPECT_NEAR(seg[i].first.z, 0.1, 1e-12);
    EXPECT_NEAR(glm::length(seg[i].second - seg[(i + 1) % 4].first), 0, 1e-12);  // a loop
    length += glm::length(seg[i].second - seg[i].first);
  }
  EXPECT_NEAR(length, 4.0, 1e-12);
  // A diagonal plane x + y = 0 cuts a rectangle 1 by √2.
  const auto diag = cut::outline(cut::plane(dvec3(0), dvec3(1, 1, 0), false, false, kUnit), kUnit);
  length = 0;
  for (const auto& e : diag) length += glm::length(e.second - e.first);
  EXPECT_NEAR(length, 2 + 2 * std::sqrt(2.0), 1e-12);
  // Outside the box: nothing to draw, no handle.
  const cut::Shape out = cut::plane(dvec3(0, 0, 0.7), dvec3(0, 0, 1), false, false, kUnit);
  EXPECT_TRUE(cut::outline(out, kUnit).empty());
  EXPECT_TRUE(cut::handles(out, kUnit, false).empty());
}

TEST(CutView, ABoxsOutlineIsClippedToTheVolume) {
  // [0, 0.5]³ in fractions of the unit box is [0, 1.2]³ − 0.5 clipped to the box: [0, 0.5]³
  // in world units... here given past the box's corner and clipped back to it.
  const cut::Shape b = cut::box(dvec3(0), dvec3(0.9), false, false, kUnit);
  const auto seg = cut::outline(b, kUnit);
  ASSERT_EQ(seg.size(), 12u);
  double length = 0;
  for (const auto& e : seg) length += glm::length(e.second - e.first);
  EXPECT_NEAR(length, 12 * 0.5, 1e-12);
}

TEST(CutView, HandlesMoveTheParametersInTheirOwnUnits) {
  // A flat volume, 1 × 0.5 × 0.25: a box given in its fractions, [0.2, 0.6] on every axis.
  const cut::Box flat{dvec3(-0.5, -0.25, -0.125), dvec3(0.5, 0.25, 0.125)};
  const cut::Shape b = cut::box(dvec3(0.2), dvec3(0.6), false, true, flat);
  const auto hs = cut::handles(b, flat, true);
  ASSERT_EQ(hs.size(), 6u);
  for (const cut::Handle& h : hs) {
    const int a = h.component;
    // On the face's centre, moving along its axis; one world unit is 1/size of a fraction.
    EXPECT_NEAR(h.direction[a], 1.0, 0);
    EXPECT_NEAR(h.perWorld, 1 / (flat.max[a] - flat.min[a]), 1e-12);
    const double face = flat.toWorld(dvec3(h.param == "max" ? 0.6 : 0.2))[a];
    EXPECT_NEAR(h.at[a], face, 1e-12) << h.name();
  }
  EXPECT_EQ(hs[1].name(), "max.0");
  // A plane's handle moves its offset, in world units; a sphere's its radius.
  const auto ph =
      cut::handles(cut::plane(dvec3(0.5), dvec3(0, 0, 1), false, true, flat), flat, true);
  ASSERT_EQ(ph.size(), 1u);
  EXPECT_EQ(ph[0].name(), "offset");
  EXPECT_EQ(ph[0].perWorld, 1.0);
  const auto sh = cut::handles(cut::sphere(dvec3(0.5), 0.1, false, true, flat), flat, true);
  ASSERT_EQ(sh.size(), 1u);
  EXPECT_EQ(sh[0].name(), "radius");
  EXPECT_NEAR(sh[0].perWorld, 1.0, 1e-12);  // the longest side is 1
}

TEST(CutView, ADragAlongAHandlesImageMovesItByWhatThatImageMeasures) {
  const cut::ViewCamera c = camera();
  cut::Handle h{dvec3(0.1, 0, 0.05), dvec3(0, 0, 1), "offset", -1, 1};
  dvec2 a, b;
  ASSERT_TRUE(cut::project(c, h.at, a));
  ASSERT_TRUE(cut::project(c, h.at + dvec3(0, 0, 0.01), b));
  // Dragging the mouse from the handle to where the point 0.01 higher lands moves it 0.01, to
  // first order: perspective shortens the image of the step by about Δ·d_z/z, 0.2% here (the
  // editor drags a few pixels a UI frame).
  EXPECT_NEAR(cut::dragDistance(c, h, b - a), 0.01, 0.01 * 0.005);
  // Across the handle's image: nothing.
  const dvec2 across(-(b - a).y, (b - a).x);
  EXPECT_NEAR(cut::dragDistance(c, h, across), 0, 1e-9);
  // Straight at the camera, a handle does not move.
  cut::Handle towards{dvec3(0), c.forward, "offset", -1, 1};
  EXPECT_EQ(cut::dragDistance(c, towards, dvec2(10, 0)), 0.0);
}

}  // namespace
