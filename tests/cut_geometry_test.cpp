// Cut geometry without GL (core/cut): each shape's signed distance against hand-computed values,
// the combinations, whose material a value is, the box-space conversion, and the distance bound
// that brick skipping relies on. Plus the validation of cut graphs (no GL either).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cut/cut_geometry.h"
#include "graph/compiler.h"
#include "graph/graph_animation.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;
using glm::dvec3;

namespace {

const cut::Box kUnit{dvec3(-0.5), dvec3(0.5)};

TEST(CutGeometry, PlaneRemovesWhatItsNormalPointsInto) {
  // Through (0, 0, 0.1), normal +z: removed above, d = −(z − 0.1).
  const cut::Shape s = cut::plane(dvec3(0, 0, 0.1), dvec3(0, 0, 2), false, false, kUnit);
  EXPECT_NEAR(cut::distance(s, dvec3(0.3, -0.2, 0.4)), -0.3, 1e-15);
  EXPECT_NEAR(cut::distance(s, dvec3(0, 0, -0.2)), 0.3, 1e-15);
  const cut::Shape inv = cut::plane(dvec3(0, 0, 0.1), dvec3(0, 0, 1), true, false, kUnit);
  EXPECT_NEAR(cut::distance(inv, dvec3(0, 0, -0.2)), -0.3, 1e-15);
}

TEST(CutGeometry, SphereRemovesItsBall) {
  const cut::Shape s = cut::sphere(dvec3(0.1, 0, 0), 0.2, false, false, kUnit);
  EXPECT_NEAR(cut::distance(s, dvec3(0.1, 0, 0)), -0.2, 1e-15);
  EXPECT_NEAR(cut::distance(s, dvec3(0.1, 0.3, 0.4)), 0.5 - 0.2, 1e-15);
  const cut::Shape keep = cut::sphere(dvec3(0.1, 0, 0), 0.2, true, false, kUnit);
  EXPECT_NEAR(cut::distance(keep, dvec3(0.1, 0.3, 0.4)), -0.3, 1e-15);
}

TEST(CutGeometry, BoxCropsAndInvertedBoxRemovesTheCorner) {
  // The box [0, 0.5]³: a crop keeps it (removed outside), inverted it is the octant removed.
  const cut::Shape crop = cut::box(dvec3(0), dvec3(0.5), false, false, kUnit);
  const cut::Shape octant = cut::box(dvec3(0), dvec3(0.5), true, false, kUnit);
  // Inside, 0.1 from the nearest face (x = 0.1): kept by the crop, 0.1 deep in the octant.
  EXPECT_NEAR(cut::distance(crop, dvec3(0.1, 0.25, 0.3)), 0.1, 1e-15);
  EXPECT_NEAR(cut::distance(octant, dvec3(0.1, 0.25, 0.3)), -0.1, 1e-15);
  // Outside past the corner (0, 0, 0) by (−0.3, −0.4, 0): 0.5 away (the edge distance).
  EXPECT_NEAR(cut::distance(crop, dvec3(-0.3, -0.4, 0.2)), -0.5, 1e-15);
  EXPECT_NEAR(cut::distance(octant, dvec3(-0.3, -0.4, 0.2)), 0.5, 1e-15);
}

TEST(CutGeometry, BoxSpaceScalesWithTheVolumesAspect) {
  // A flat box: 1 × 0.5 × 0.25 world units.
  const cut::Box flat{dvec3(-0.5, -0.25, -0.125), dvec3(0.5, 0.25, 0.125)};
  const cut::Shape s = cut::plane(dvec3(0.5, 0.5, 0.5), dvec3(1, 1, 0), false, true, flat);
  // The normal in fractions (1, 1, 0) is (1/1, 1/0.5, 0) in world units, normalized.
  const dvec3 n = glm::normalize(dvec3(1, 2, 0));
  EXPECT_NEAR(glm::length(s.normal - n), 0, 1e-15);
  EXPECT_NEAR(glm::length(s.point), 0, 1e-15);  // the box's centre
  // The fraction plane x + y = 1 (through (1, 0) and (0, 1) in fractions) maps onto this plane.
  EXPECT_NEAR(cut::distance(s, flat.toWorld(dvec3(1, 0, 0.3))), 0, 1e-15);
  EXPECT_NEAR(cut::distance(s, flat.toWorld(dvec3(0, 1, 0.9))), 0, 1e-15);
  // A radius is a fraction of the longest side; a box maps corner to corner.
  EXPECT_DOUBLE_EQ(cut::sphere(dvec3(0.5), 0.25, false, true, flat).radius, 0.25);
  const cut::Shape b = cut::box(dvec3(0.5, 0, 0), dvec3(1, 1, 1), false, true, flat);
  EXPECT_NEAR(glm::length(b.point - dvec3(0.25, 0, 0)), 0, 1e-15);
  EXPECT_NEAR(glm::length(b.halfSize - dvec3(0.25, 0.25, 0.125)), 0, 1e-15);
}

TEST(CutGeometry, UnionAndIntersectionOfRemovedRegions) {
  cut::Group g;
  g.shapes = {cut::plane(dvec3(0), dvec3(1, 0, 0), false, false, kUnit),   // removes x > 0
              cut::plane(dvec3(0), dvec3(0, 1, 0), false, false, kUnit)};  // removes y > 0
  const dvec3 onlyX(0.2, -0.1, 0);
  g.combine = cut::Combine::Union;
  EXPECT_NEAR(cut::groupDistance(g, onlyX), -0.2, 1e-15);  // removed by the first
  g.combine = cut::Combine::Intersection;
  EXPECT_NEAR(cut::groupDistance(g, onlyX), 0.1, 1e-15);                // kept: the second keeps it
  EXPECT_NEAR(cut::groupDistance(g, dvec3(0.2, 0.3, 0)), -0.2, 1e-15);  // the quadrant
}

TEST(CutGeometry, PerSurfaceGroupsAndTheLightsView) {
  cut::CutSet c;
  cut::Group skin;  // removes z > 0 of surface 0 only, for the camera alone
  skin.shapes = {cut::plane(dvec3(0), dvec3(0, 0, 1), false, false, kUnit)};
  skin.surfaces = 1u << 0;
  skin.physical = false;
  cut::Group all;  // a physical sphere for every surface
  all.shapes = {cut::sphere(dvec3(0.3, 0, 0), 0.1, false, false, kUnit)};
  c.groups = {skin, all};
  c.iso = {0.3f, 0.6f};
  const dvec3 p(0, 0, 0.2);
  int group = -2;
  EXPECT_NEAR(cut::surfaceDistance(c, p, 0, cut::View::Camera, &group), -0.2, 1e-15);
  EXPECT_EQ(group, 0);
  // Surface 1 is cut by the sphere alone: distance to it, 0.2·√… from (0.3, 0, 0).
  EXPECT_NEAR(cut::surfaceDistance(c, p, 1, cut::View::Camera),
              std::sqrt(0.3 * 0.3 + 0.2 * 0.2) - 0.1, 1e-15);
  // Light rays do not see the camera's group.
  EXPECT_NEAR(cut::surfaceDistance(c, p, 0, cut::View::Light),
              std::sqrt(0.3 * 0.3 + 0.2 * 0.2) - 0.1, 1e-15);
  EXPECT_TRUE(c.perSurface());
  // Material: value 0.45 is surface 0's (between 0.3 and 0.6), 0.1 too (below every surface),
  // 0.7 surface 1's: removed for the camera at p only in surface 0's material.
  EXPECT_TRUE(cut::removesMaterial(c, p, 0.45, cut::View::Camera));
  EXPECT_TRUE(cut::removesMaterial(c, p, 0.1, cut::View::Camera));
  EXPECT_FALSE(cut::removesMaterial(c, p, 0.7, cut::View::Camera));
  EXPECT_FALSE(cut::removesMaterial(c, p, 0.45, cut::View::Light));
}

TEST(CutGeometry, MaterialOfTakesTheLargestIsovalueBelow) {
  EXPECT_EQ(cut::materialOf({0.6f, 0.3f}, 0.45), 1);  // listed in any order
  EXPECT_EQ(cut::materialOf({0.6f, 0.3f}, 0.7), 0);
  EXPECT_EQ(cut::materialOf({0.6f, 0.3f}, 0.2), 1);  // below both: the outermost's
  EXPECT_EQ(cut::materialOf({0.5f}, 0.9), 0);
}

// Brick skipping trusts |d(p) − d(q)| ≤ |p − q|: a ball around a brick with d < −radius is
// wholly removed. A distance scaled wrong (a box's inside by 2, a normal left unnormalized)
// breaks it.
TEST(CutGeometry, DistancesNeverExceedTheWayToTheBoundary) {
  cut::Group g;
  g.shapes = {cut::plane(dvec3(0.1, 0, 0), dvec3(0, 3, 4), false, false, kUnit),
              cut::sphere(dvec3(0, 0.1, 0), 0.3, true, false, kUnit),
              cut::box(dvec3(-0.2, -0.3, -0.1), dvec3(0.25, 0.2, 0.4), false, false, kUnit),
              cut::box(dvec3(0, 0, 0), dvec3(0.5, 0.5, 0.5), true, false, kUnit)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (auto combine : {cut::Combine::Union, cut::Combine::Intersection}) {
    g.combine = combine;
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const dvec3 p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng));
      const double ratio =
          std::fabs(cut::groupDistance(g, p) - cut::groupDistance(g, q)) / glm::length(p - q);
      worst = std::max(worst, ratio);
    }
    EXPECT_LE(worst, 1.0 + 1e-12);
    EXPECT_GT(worst, 0.9);  // and not a loose bound either: the plane is exact
  }
}

TEST(CutGeometry, ChecksSayWhatWouldBeValid) {
  EXPECT_NE(cut::checkPlaneNormal(dvec3(0)).find("nonzero"), std::string::npos);
  EXPECT_EQ(cut::checkPlaneNormal(dvec3(0, 0, 1e-3)), "");
  EXPECT_NE(cut::checkBox(dvec3(0), dvec3(1, 0, 1)).find("empty along y"), std::string::npos);
  EXPECT_NE(cut::checkBox(dvec3(0.5, 0, 0), dvec3(0.2, 1, 1)).find("inside out along x"),
            std::string::npos);
  EXPECT_EQ(cut::checkBox(dvec3(0), dvec3(1)), "");
  EXPECT_NE(cut::checkRadius(0), "");
}

// Validation of whole cut graphs: each error names the node and what would be valid.
std::string errorsOf(const std::string& nodes) {
  Diagnostics d;
  Graph g = parseGraph("strata: 1\nname: t\nnodes:\n" + nodes, "g.yaml", builtinRegistry(), d);
  if (d.ok()) compileGraph(g, builtinRegistry(), d);
  return d.str();
}

const std::string kScene =
    "  vol: {type: Volume, procedural: sphere}\n"
    "  cam: {type: Camera}\n"
    "  surf: {type: Surfaces, iso: [0.3, 0.6]}\n"
    "  sky: {type: Environment, kind: uniform}\n"
    "  hit: {type: FirstHit, volume: cv, camera: cam, surfaces: surf}\n"
    "  out: {type: Output, image: comp, path: o.exr}\n"
    "  comp: {type: Composite, layers: [hit.mask]}\n";

TEST(CutValidation, AGoodCutGraphCompiles) {
  EXPECT_EQ(errorsOf(kScene + "  lid: {type: CutPlane, normal: [0, 0, 1]}\n"
                              "  cv: {type: Cutaway, volume: vol, cuts: [{input: lid}], only: [0], "
                              "surfaces: surf}\n"),
            "");
}

TEST(CutValidation, BadShapesAndLinksAreErrorsNamingTheNode) {
  const std::string cv = "  cv: {type: Cutaway, volume: vol, cuts: [{input: s}]}\n";
  std::string e = errorsOf(kScene + cv + "  s: {type: CutPlane, normal: [0, 0, 0]}\n");
  EXPECT_NE(e.find("g.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("'s'"), std::string::npos) << e;
  EXPECT_NE(e.find("nonzero vector"), std::string::npos) << e;
  e = errorsOf(kScene + cv + "  s: {type: CutBox, min: [0, 0, 0], max: [1, 0, 1]}\n");
  EXPECT_NE(e.find("empty along y"), std::string::npos) << e;
  e = errorsOf(kScene + cv + "  s: {type: CutBox, min: [0.6, 0, 0], max: [0.5, 1, 1]}\n");
  EXPECT_NE(e.find("inside out along x"), std::string::npos) << e;
  e = errorsOf(kScene + cv + "  s: {type: CutSphere, radius: 0}\n");
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
  // A surface index the Surfaces node does not have.
  e = errorsOf(
      kScene +
      "  s: {type: CutPlane}\n"
      "  cv: {type: Cutaway, volume: vol, cuts: [{input: s}], only: [2], surfaces: surf}\n");
  EXPECT_NE(e.find("names surface 2, but Surfaces 'surf' has 2 (valid: 0 to 1)"), std::string::npos)
      << e;
  // 'only' without the Surfaces that tell materials apart.
  e = errorsOf(kScene +
               "  s: {type: CutPlane}\n"
               "  cv: {type: Cutaway, volume: vol, cuts: [{input: s}], only: [0]}\n");
  EXPECT_NE(e.find("link 'surfaces'"), std::string::npos) << e;
  // A Cutaway with no shape.
  e = errorsOf(kScene + "  cv: {type: Cutaway, volume: vol, cuts: []}\n");
  EXPECT_NE(e.find("at least one shape"), std::string::npos) << e;
  // The cut's Surfaces are not the ones FirstHit finds.
  e = errorsOf(
      kScene +
      "  other: {type: Surfaces, iso: [0.3, 0.6]}\n  s: {type: CutPlane}\n"
      "  cv: {type: Cutaway, volume: vol, cuts: [{input: s}], only: [0], surfaces: other}\n");
  EXPECT_NE(e.find("link both to the same Surfaces node"), std::string::npos) << e;
}

TEST(CutValidation, ALightCacheOnAnotherVolumeThanTheCutOneIsAnError) {
  const std::string e = errorsOf(
      kScene +
      "  s: {type: CutPlane}\n"
      "  cv: {type: Cutaway, volume: vol, cuts: [{input: s}]}\n"
      "  tf: {type: TransferFunction}\n"
      "  lc: {type: LightCache, volume: vol, transfer: tf, environment: sky}\n"
      "  fs: {type: FastScatter, hit: hit, environment: sky, transfer: tf, light_cache: lc}\n"
      "  comp2: {type: Composite, layers: [fs]}\n"
      "  out2: {type: Output, image: comp2, path: p.exr}\n");
  EXPECT_NE(e.find("'lc'"), std::string::npos) << e;
  EXPECT_NE(e.find("link the cache's 'volume' to 'cv'"), std::string::npos) << e;
}

}  // namespace

namespace {

TEST(CutValidation, EveryValueOfAShapeIsKeyableAndSettable) {
  // A shot that lowers a plane and grows a box: the tracks reach the shapes' values as --set
  // names them, and a value the shape refuses is refused before anything renders.
  const std::string graph = kScene +
                            "  lid: {type: CutPlane, normal: [0, 0, 1]}\n"
                            "  corner: {type: CutBox, min: [0.5, 0.5, 0.5], max: [1, 1, 1], "
                            "invert: true}\n"
                            "  cv: {type: Cutaway, volume: vol, cuts: [{input: lid}, {input: "
                            "corner}]}\n";
  Diagnostics d;
  Graph g = parseGraph("strata: 1\nname: t\nnodes:\n" + graph +
                           "animation:\n  frames: [1, 5]\n  tracks:\n"
                           "    lid.offset: [[1, 0, linear], [5, -0.2]]\n"
                           "    corner.min: [[1, [0.5, 0.5, 0.5], linear], [5, [0.3, 0.5, 0.5]]]\n",
                       "g.yaml", builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  ASSERT_EQ(applyAnimationFrame(g, builtinRegistry(), 3), "");
  EXPECT_EQ(g.find("lid")->param("offset")->value, Value(-0.1));
  EXPECT_EQ(g.find("corner")->param("min")->value, Value(std::vector<double>{0.4, 0.5, 0.5}));
  EXPECT_EQ(applyOverride(g, builtinRegistry(), "lid.normal=[1, 0, 0]"), "");
  EXPECT_NE(applyOverride(g, builtinRegistry(), "corner.radius=1").find("no parameter"),
            std::string::npos);
  // A track that takes the box inside out at frame 5 is an error, not a broken frame.
  Diagnostics d2;
  parseGraph("strata: 1\nname: t\nnodes:\n" + graph +
                 "animation:\n  frames: [1, 5]\n  tracks:\n"
                 "    corner.min: [[1, [0.5, 0.5, 0.5], linear], [5, [1.2, 0.5, 0.5]]]\n",
             "g.yaml", builtinRegistry(), d2);
  EXPECT_NE(d2.str().find("inside out along x"), std::string::npos) << d2.str();
}

}  // namespace
