// Camera tracks of whole poses (core/anim/camera_path, the graph's `cam.pose`), against the
// test's own spherical geometry: keys are met exactly, the direction turns along the great
// circle at a steady rate, the distance holds between equal keys, and the bad inputs say why.
#include <gtest/gtest.h>

#include <cmath>

#include "anim/camera_path.h"
#include "graph/graph_animation.h"
#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "nodes.h"

using namespace strata;
using glm::dvec3;

namespace {

anim::PoseKey key(double frame, double az, double el, double dist, dvec3 target = dvec3(0)) {
  anim::PoseKey k;
  k.frame = frame;
  k.pose.azimuth = az;
  k.pose.elevation = el;
  k.pose.distance = dist;
  k.pose.target = target;
  return k;
}

// The unit vector from the target to the camera, written out (azimuth 0 from +Y, 90 from +X).
dvec3 dir(double azDeg, double elDeg) {
  const double a = azDeg * M_PI / 180, e = elDeg * M_PI / 180;
  return {std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)};
}

// atan2 of the cross and dot products: accurate at small angles too (acos is not).
double angle(const dvec3& a, const dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

TEST(CameraPath, KeysAreMetAndTheDirectionFollowsTheGreatCircleAtASteadyRate) {
  const anim::CameraPath path({key(1, 0, 0, 2), key(11, 90, 60, 3, dvec3(0, 0, 0.2))});
  const auto a = path.at(1), b = path.at(11);
  EXPECT_DOUBLE_EQ(a.azimuth, 0);
  EXPECT_DOUBLE_EQ(b.elevation, 60);
  EXPECT_DOUBLE_EQ(b.distance, 3);
  // Halfway: the bisector of the two directions (not the angles' average, azimuth 45 and
  // elevation 30, which lies off the great circle).
  const dvec3 d0 = dir(0, 0), d1 = dir(90, 60);
  const auto mid = path.at(6);
  EXPECT_NEAR(angle(mid.direction(), d0 + d1), 0, 1e-12);
  EXPECT_NEAR(mid.elevation, std::asin(glm::normalize(d0 + d1).z) * 180 / M_PI, 1e-9);
  // A quarter of the way: a quarter of the angle, on the circle (no component off its plane).
  const double omega = angle(d0, d1);
  const auto q = path.at(3.5);
  EXPECT_NEAR(angle(q.direction(), d0), omega / 4, 1e-12);
  EXPECT_NEAR(glm::dot(q.direction(), glm::normalize(glm::cross(d0, d1))), 0, 1e-12);
  // Two keys with auto-clamped (flat-ended) handles: the distance and target halfway are the
  // keys' means, and never outside them.
  EXPECT_NEAR(mid.distance, 2.5, 1e-12);
  EXPECT_NEAR(mid.target.z, 0.1, 1e-12);
  for (double f = 1; f <= 11; f += 0.25) {
    EXPECT_GE(path.at(f).distance, 2 - 1e-12);
    EXPECT_LE(path.at(f).distance, 3 + 1e-12);
  }
}

TEST(CameraPath, AroundTheHeadInFourKeysNeitherWobblesNorPassesThroughIt) {
  // Four keys at 90-degree turns, the same elevation and distance: every frame is at distance 2
  // from the target (the path is on the sphere), the azimuth only grows, and each segment stays
  // on its great circle.
  const anim::CameraPath path(
      {key(1, 0, 10, 2), key(7, 90, 10, 2), key(13, 180, 10, 2), key(19, 270, 10, 2)});
  double last = -1;
  for (double f = 1; f <= 19; f += 0.125) {
    const auto p = path.at(f);
    EXPECT_NEAR(glm::length(p.position() - p.target), 2.0, 1e-12) << f;
    EXPECT_GT(p.azimuth, last) << f;
    last = p.azimuth;
    const int seg = std::min(2, int((f - 1) / 6));
    const dvec3 n = glm::cross(dir(90.0 * seg, 10), dir(90.0 * (seg + 1), 10));
    EXPECT_NEAR(glm::dot(p.direction(), glm::normalize(n)), 0, 1e-12) << f;
  }
}

TEST(CameraPath, AzimuthReadsOnAcrossTheTurnAndEasesShapeTime) {
  const anim::CameraPath turn({key(0, 350, 0, 2), key(10, 370, 0, 2)});
  EXPECT_NEAR(turn.at(5).azimuth, 360, 1e-9);  // not 0, not -0: on from 350
  anim::PoseKey a = key(0, 0, 0, 2);
  a.ease = anim::Ease::InOut;
  const anim::CameraPath eased({a, key(10, 90, 0, 2)});
  EXPECT_NEAR(eased.at(5).azimuth, 45, 1e-9);  // in-out is symmetric about the middle
  EXPECT_LT(eased.at(2.5).azimuth, 90.0 / 4);  // and slow at the start
}

TEST(CameraPath, LookAtAndTheChecks) {
  const auto p =
      anim::OrbitPose::lookAt(dvec3(1, 1, std::sqrt(2.0)) + dvec3(0, 0, 0.1), dvec3(0, 0, 0.1));
  EXPECT_NEAR(p.azimuth, 45, 1e-12);
  EXPECT_NEAR(p.elevation, 45, 1e-12);
  EXPECT_NEAR(p.distance, 2, 1e-12);
  EXPECT_NE(anim::CameraPath::check({key(1, 0, 0, 2), key(2, 180, 0, 2)}).find("opposite side"),
            std::string::npos);
  EXPECT_NE(anim::CameraPath::check({key(2, 0, 0, 2), key(2, 10, 0, 2)}).find("increase"),
            std::string::npos);
  EXPECT_NE(anim::CameraPath::check({key(1, 0, 0, 0)}).find("positive"), std::string::npos);
}

// The graph file's form.
std::string graph(const std::string& tracks) {
  return "strata: 1\nname: p\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere}\n"
         "  cam: {type: Camera, distance: 1.6}\n"
         "  surf: {type: Surfaces, iso: [0.5]}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  comp: {type: Composite, layers: [hit.mask]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n"
         "animation:\n  frames: [1, 20]\n  tracks:\n" +
         tracks;
}

std::string errorsOf(const std::string& text) {
  Diagnostics d;
  parseGraph(text, "p.yaml", builtinRegistry(), d);
  return d.str();
}

TEST(CameraPath, GraphTracksSetTheCameraAndRefuseWhatCannotBe) {
  Diagnostics d;
  Graph g = parseGraph(graph("    cam.pose:\n"
                             "      - {frame: 1, azimuth: 0, elevation: 0}\n"
                             "      - {frame: 11, position: [0, 0.8, 1.3856406460551], "
                             "target: [0, 0, 0]}\n"),
                       "p.yaml", builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  ASSERT_EQ(g.animation->poses.size(), 1u);
  // The second key from its position: elevation 60, azimuth 0, distance 1.6. At frame 6, 30.
  Graph at = g;
  std::vector<std::pair<std::string, std::string>> applied;
  ASSERT_EQ(applyAnimationFrame(at, builtinRegistry(), 6, &applied), "");
  const ParamView p(builtinRegistry().find("Camera")->params, at.find("cam")->params);
  EXPECT_NEAR(p.number("elevation"), 30, 1e-9);
  EXPECT_NEAR(p.number("distance"), 1.6, 1e-9);  // the key left it out: the camera's own
  EXPECT_EQ(applied.size(), 4u);
  // A path over the pole: the great circle from azimuth 0 to 180 at elevation 80 rises to 90.
  std::string e =
      errorsOf(graph("    cam.pose:\n      - {frame: 1, azimuth: 0, elevation: 80}\n"
                     "      - {frame: 9, azimuth: 180, elevation: 80}\n"));
  EXPECT_NE(e.find("track 'cam.pose': at frame 5: "), std::string::npos) << e;
  EXPECT_NE(e.find("elevation"), std::string::npos) << e;
  e = errorsOf(graph("    cam.pose:\n      - {frame: 1, azimuth: 0, position: [0, 1, 0]}\n"));
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  e = errorsOf(graph("    cam.pose:\n      - {frame: 1, azimut: 0}\n"));
  EXPECT_NE(e.find("unknown key 'azimut'"), std::string::npos) << e;
  e = errorsOf(graph("    surf.pose:\n      - {frame: 1, azimuth: 0}\n"));
  EXPECT_NE(e.find("a pose track keys a Camera"), std::string::npos) << e;
  e =
      errorsOf(graph("    cam.pose:\n      - {frame: 1, azimuth: 0}\n"
                     "    cam.azimuth: [[1, 0], [5, 10]]\n"));
  EXPECT_NE(e.find("keys a value that track 'cam.pose' sets"), std::string::npos) << e;
  e = errorsOf(
      graph("    cam.pose:\n      - {frame: 1, azimuth: 0}\n      - {frame: 1, azimuth: 5}\n"));
  EXPECT_NE(e.find("increase"), std::string::npos) << e;
}

}  // namespace
