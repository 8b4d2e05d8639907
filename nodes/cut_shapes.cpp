// CutPlane, CutSphere, CutBox: one cut-away shape each, every number its own parameter so that
// --set, jobs files and animation tracks reach it (`lid.offset`, `octant.min`). A Cutaway
// applies them to a volume.
#include "cut/cut_geometry.h"
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

glm::dvec3 vec(const ParamView& p, const char* name) {
  return glm::dvec3(p.vec3(name));
}

ParamDecl spaceParam() {
  return enumParam("space", "box", {"box", "world"},
                   "box: positions are fractions of the volume's box (0 at its min corner, 1 at "
                   "its max) and a radius a fraction of its longest side; world: world units");
}

ParamDecl invertParam(const char* what) {
  return boolParam("invert", false, what);
}

OutputDecl cutOutput() {
  return {"cut", PortType::Cut, "the shape, for a Cutaway's 'cuts'"};
}

class ShapeNode : public NodeImpl {
 public:
  explicit ShapeNode(cut::Kind kind) : kind_(kind) {}
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    auto s = std::make_shared<CutShapeResource>();
    s->kind = kind_;
    s->invert = p.flag("invert");
    s->inBox = p.text("space") == "box";
    switch (kind_) {
      case cut::Kind::Plane: {
        s->a = vec(p, "point");
        s->b = vec(p, "normal");
        // The offset moves the plane along its normal, in world units: one number to animate.
        s->offset = p.number("offset");
        break;
      }
      case cut::Kind::Sphere:
        s->a = vec(p, "center");
        s->radius = p.number("radius");
        break;
      case cut::Kind::Box:
        s->a = vec(p, "min");
        s->b = vec(p, "max");
        break;
    }
    ctx.setOutput("cut", s);
  }

 private:
  cut::Kind kind_;
};

void report(const std::string& why, const NodeSpec& n, const char* param, Diagnostics& diags) {
  if (why.empty()) return;
  const ParamSpec* ps = n.param(param);
  diags.error(ps ? ps->loc : n.loc, n.id, why);
}

}  // namespace

NodeDecl cutPlaneDecl() {
  NodeDecl d;
  d.type = "CutPlane";
  d.category = NodeCategory::Resource;
  d.doc =
      "A plane cut: removes the half-space its normal points into (invert: keeps it). Move it "
      "with 'offset', along the normal, in world units.";
  d.params = {
      spaceParam(),
      vec3Param("point", std::vector<double>{0.5, 0.5, 0.5}, "a point on the plane"),
      vec3Param("normal", std::vector<double>{0, 0, 1},
                "points into what is removed (in box space, scaled with the box's aspect)"),
      sliderRange(
          floatParam("offset", 0.0, "moves the plane along its normal (world units)", -10, 10), -1,
          1),
      invertParam("remove the other side"),
  };
  d.outputs = {cutOutput()};
  d.check = [](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    report(cut::checkPlaneNormal(vec(p, "normal")), n, "normal", diags);
  };
  d.create = [] { return std::make_unique<ShapeNode>(cut::Kind::Plane); };
  return d;
}

NodeDecl cutSphereDecl() {
  NodeDecl d;
  d.type = "CutSphere";
  d.category = NodeCategory::Resource;
  d.doc = "A sphere cut: removes the ball (invert: keeps only the ball).";
  d.params = {
      spaceParam(),
      vec3Param("center", std::vector<double>{0.5, 0.5, 0.5}, "the centre"),
      sliderRange(floatParam("radius", 0.25, "the radius", 0, 100), 0, 1),
      invertParam("remove everything outside the ball instead"),
  };
  d.outputs = {cutOutput()};
  d.check = [](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    report(cut::checkRadius(p.number("radius")), n, "radius", diags);
  };
  d.create = [] { return std::make_unique<ShapeNode>(cut::Kind::Sphere); };
  return d;
}

NodeDecl cutBoxDecl() {
  NodeDecl d;
  d.type = "CutBox";
  d.category = NodeCategory::Resource;
  d.doc =
      "An axis-aligned box: keeps its inside (a crop); inverted, removes it (a corner, an "
      "octant).";
  d.params = {
      spaceParam(),
      vec3Param("min", std::vector<double>{0, 0, 0}, "the box's low corner"),
      vec3Param("max", std::vector<double>{1, 1, 1}, "the box's high corner"),
      invertParam("remove the inside instead (the octant cut)"),
  };
  d.outputs = {cutOutput()};
  d.check = [](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    report(cut::checkBox(vec(p, "min"), vec(p, "max")), n, "max", diags);
  };
  d.create = [] { return std::make_unique<ShapeNode>(cut::Kind::Box); };
  return d;
}

}  // namespace strata::nodes
