// TransferFunction: piecewise-linear opacity and colour over the normalized value. Opacity is
// given per reference step and corrected for the step a pass actually takes (see opacity.h).
#include <algorithm>

#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

// Piecewise-linear interpolation through points sorted by x; flat beyond the ends.
double interpolate(const std::vector<Tuple>& pts, double x, size_t component) {
  if (x <= pts.front()[0]) return pts.front()[component];
  for (size_t i = 1; i < pts.size(); ++i)
    if (x <= pts[i][0]) {
      const double span = pts[i][0] - pts[i - 1][0];
      const double t = span > 0 ? (x - pts[i - 1][0]) / span : 1.0;
      return pts[i - 1][component] + t * (pts[i][component] - pts[i - 1][component]);
    }
  return pts.back()[component];
}

class TransferFunctionNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    const auto opacity = p.tuples("opacity");
    const auto color = p.tuples("color");
    const int n = static_cast<int>(p.integer("resolution"));
    std::vector<float> lut(size_t(n) * 4);
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) / n;
      for (int c = 0; c < 3; ++c) lut[4 * i + c] = float(interpolate(color, x, 1 + c));
      lut[4 * i + 3] = float(interpolate(opacity, x, 1));
    }
    auto r = std::make_shared<TransferResource>();
    r->lut = std::make_shared<gl::Texture>(gl::Texture::create1D(GL_RGBA32F, n));
    ctx.gpu().countTexture();
    glTextureSubImage1D(r->lut->id(), 0, 0, n, GL_RGBA, GL_FLOAT, lut.data());
    r->size = n;
    r->referenceStepVoxels = float(p.number("reference_step"));
    ctx.setOutput("transfer", r);
  }
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  for (const char* name : {"opacity", "color"}) {
    const auto pts = p.tuples(name);
    for (size_t i = 1; i < pts.size(); ++i)
      if (pts[i][0] < pts[i - 1][0]) {
        diags.error(n.param(name) ? n.param(name)->loc : n.loc, n.id,
                    std::string("'") + name + "' points must be sorted by value (x)");
        break;
      }
  }
}

}  // namespace

NodeDecl transferFunctionDecl() {
  NodeDecl d;
  d.type = "TransferFunction";
  d.category = NodeCategory::Resource;
  d.doc = "Attenuation between isosurfaces: opacity and colour over the normalized value.";
  d.params = {
      tuplesParam("opacity", std::vector<Tuple>{{0, 0}, {1, 1}}, 2,
                  "[[value, opacity per reference step], ...], sorted by value", 0, 1),
      tuplesParam("color", std::vector<Tuple>{{0, 1, 1, 1}, {1, 1, 1, 1}}, 4,
                  "[[value, r, g, b], ...], sorted by value", 0, 1),
      floatParam("reference_step", 1.0, "the step (voxels) the opacities are given for", 1e-6),
      intParam("resolution", 256, "lookup-table entries", 2, 65536),
  };
  d.outputs = {{"transfer", PortType::Transfer, "the lookup table"}};
  d.check = check;
  d.create = [] { return std::make_unique<TransferFunctionNode>(); };
  return d;
}

}  // namespace strata::nodes
