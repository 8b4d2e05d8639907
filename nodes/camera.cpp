// Camera: an orbit around a target in strata's Z-up world.
#include <cmath>

#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

class CameraNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    auto c = std::make_shared<CameraResource>();
    c->width = int(p.integer("width"));
    c->height = int(p.integer("height"));
    c->fovYDeg = float(p.number("fov"));
    const std::vector<double> j = p.list("jitter");
    c->jitter = glm::vec2(float(j[0]), float(j[1]));
    c->target = p.vec3("target");
    const double az = glm::radians(p.number("azimuth"));
    const double el = glm::radians(p.number("elevation"));
    const double dist = p.number("distance");
    // Azimuth 0 looks from +Y (the front of a RAS-ordered head) towards the target.
    const glm::dvec3 offset(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    c->position = c->target + glm::vec3(offset * dist);
    c->forward = glm::normalize(c->target - c->position);
    c->right = glm::normalize(glm::cross(c->forward, glm::vec3(0, 0, 1)));
    c->up = glm::cross(c->right, c->forward);
    ctx.setOutput("camera", c);
  }
};

}  // namespace

NodeDecl cameraDecl() {
  NodeDecl d;
  d.type = "Camera";
  d.category = NodeCategory::Resource;
  d.doc = "Orbit camera: azimuth about the vertical (Z) axis, elevation above the horizon.";
  d.params = {
      intParam("width", 512, "image width (pixels)", 1, 16384),
      intParam("height", 512, "image height (pixels)", 1, 16384),
      floatParam("azimuth", 0.0, "degrees about Z, a compass bearing: 0 looks from +Y, 90 from +X",
                 -3600, 3600),
      floatParam("elevation", 0.0, "degrees above the horizon", -89.9, 89.9),
      floatParam("distance", 2.4, "from the target, world units (the volume's longest side is 1)",
                 1e-4, 1e4),
      floatParam("fov", 30.0, "vertical field of view (degrees)", 0.01, 179),
      vec3Param("target", std::vector<double>{0, 0, 0}, "the point orbited"),
      listParam("jitter", std::vector<double>{0.5, 0.5},
                "sub-pixel sample position [x, y] in [0, 1); 0.5 is the pixel centre", 0, 0.999999),
  };
  d.outputs = {{"camera", PortType::Camera, "the view"}};
  // The pose moves the view, not the scene (the size does change the scene: other pixels).
  d.viewParams = {"azimuth", "elevation", "distance", "fov", "target", "jitter"};
  d.check = [](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    if (p.list("jitter").size() != 2)
      diags.error(n.param("jitter")->loc, n.id, "'jitter' is [x, y]");
  };
  d.create = [] { return std::make_unique<CameraNode>(); };
  return d;
}

}  // namespace strata::nodes
