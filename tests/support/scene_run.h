#pragma once
// A graph on the procedural sphere (field 1 − 2|x|, box [−0.5, 0.5]³) rendered once, with its
// outputs at hand, and the geometry tests compute their expectations with.
#include <algorithm>
#include <cmath>
#include <string>

#include "exec/executor.h"
#include "nodes.h"
#include "support/test_support.h"

namespace strata::test {

struct Scene {
  TempDir dir;
  Executor exec{gpu(), builtinRegistry()};
  RunSettings rs;
  RunReport report;
  // `nodes` gets `vol` (the sphere, dims³) and `cam` (size², with `camera`'s pose) for free.
  explicit Scene(const std::string& nodes, const std::string& camera, int size = 33,
                 int dims = 96) {
    exec.setGraph(graphFromText(
        "strata: 1\nname: s\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [" +
            std::to_string(dims) + ", " + std::to_string(dims) + ", " + std::to_string(dims) +
            "]}\n"
            "  cam: {type: Camera, width: " +
            std::to_string(size) + ", height: " + std::to_string(size) + ", " + camera + "}\n" +
            nodes,
        dir.path().string()));
    rs.graphDir = rs.outputDir = dir.path().string();
    report = exec.run(rs);
  }
  Pixels image(const std::string& node, const std::string& port) {
    return readBack(*exec.output(node, port));
  }
  std::shared_ptr<const HitResource> hit(const std::string& node = "hit") {
    return std::dynamic_pointer_cast<const HitResource>(exec.output(node, "hit"));
  }
};

// Distance from p along unit d to the exit of the volume's box [−0.5, 0.5]³ (p inside).
inline double boxExit(const glm::dvec3& p, const glm::dvec3& d) {
  double t = 1e30;
  for (int a = 0; a < 3; ++a)
    if (d[a] != 0) t = std::min(t, ((d[a] > 0 ? 0.5 : -0.5) - p[a]) / d[a]);
  return t;
}

// The orbit camera's eye (README: azimuth 0 looks from +Y, 90 from +X; Z up).
inline glm::dvec3 eyeAt(double azDeg, double elDeg, double distance) {
  const double az = azDeg * M_PI / 180, el = elDeg * M_PI / 180;
  return distance *
         glm::dvec3(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

}  // namespace strata::test
