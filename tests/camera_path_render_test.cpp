// A camera path rendered: at keys and between them, a known point of the sphere lands on the
// pixel the test's own camera (its own slerp of the keys, its own projection) puts it on.
#include <gtest/gtest.h>

#include <cmath>

#include "exec/executor.h"
#include "graph/graph_animation.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;
using glm::dvec3;

namespace {

dvec3 dir(double azDeg, double elDeg) {
  const double a = azDeg * M_PI / 180, e = elDeg * M_PI / 180;
  return {std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e)};
}

TEST(CameraPathRender, AKnownPointLandsWhereTheTestsOwnCameraPutsIt) {
  // Two keys far apart in both angles (where slerp and a blend of the angles part by 8 degrees
  // of elevation halfway) and in distance; the sphere of radius 0.25 at the origin.
  const int size = 48;
  const std::string text =
      "strata: 1\nname: path\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
      "  cam: {type: Camera, width: 48, height: 48, fov: 30}\n"
      "  surf: {type: Surfaces, iso: [0.5], units: normalized}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  comp: {type: Composite, layers: [hit.mask]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n"
      "animation:\n  frames: [1, 9]\n  tracks:\n    cam.pose:\n"
      "      - {frame: 1, azimuth: 0, elevation: 0, distance: 1.4, interp: linear}\n"
      "      - {frame: 9, azimuth: 90, elevation: 60, distance: 1.8}\n";
  test::TempDir dir_;
  const Graph base = test::graphFromText(text, dir_.path().string());
  const dvec3 d0 = dir(0, 0), d1 = dir(90, 60);
  const double omega = std::acos(glm::dot(d0, d1));
  for (int frame : {1, 3, 5, 9}) {
    Graph g = base;
    ASSERT_EQ(applyAnimationFrame(g, builtinRegistry(), frame), "");
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(g);
    RunSettings rs;
    rs.graphDir = rs.outputDir = dir_.path().string();
    exec.run(rs);
    auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
    const auto pos = test::readTexture(*hit->position);
    // The test's camera: slerp at the frame's fraction, the distance linear (the key says so).
    const double t = (frame - 1) / 8.0;
    const dvec3 d = (std::sin((1 - t) * omega) * d0 + std::sin(t * omega) * d1) / std::sin(omega);
    const dvec3 eye = (1.4 + 0.4 * t) * d;
    const dvec3 fwd = glm::normalize(-eye), right = glm::normalize(glm::cross(fwd, dvec3(0, 0, 1)));
    const dvec3 up = glm::cross(right, fwd);
    const double tanHalf = std::tan(15 * M_PI / 180);
    // Points of the sphere facing the camera, off its centre in every direction.
    int checked = 0;
    for (const dvec3& off : {dvec3(0), right * 0.4 + up * 0.2, up * -0.5, right * -0.3}) {
      const dvec3 p = 0.25 * glm::normalize(d + off);
      const dvec3 v = p - eye;
      const double z = glm::dot(v, fwd);
      const double x = (glm::dot(v, right) / z / tanHalf + 1) * 0.5 * size;
      const double y = (1 - glm::dot(v, up) / z / tanHalf) * 0.5 * size;
      const int px = int(x), py = int(y);
      ASSERT_TRUE(px >= 0 && py >= 0 && px < size && py < size) << frame;
      const float* q = pos.at(px, py);
      ASSERT_GE(q[3], 0.0f) << "frame " << frame << ": pixel " << px << ", " << py << " missed";
      // Within a pixel's footprint on the surface (about 0.02 world units here, more where the
      // surface slants), far below what a wrong pose moves it.
      EXPECT_LT(glm::length(dvec3(q[0], q[1], q[2]) - p), 0.04)
          << "frame " << frame << ", point " << p.x << ", " << p.y << ", " << p.z;
      ++checked;
    }
    EXPECT_EQ(checked, 4);
  }
}

}  // namespace
