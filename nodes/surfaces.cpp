// Surfaces: the ordered set of isosurfaces where light scatters, each with its Phong material
// (the paper's phase function model, section 3).
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

const char* kPerSurface[] = {"kd", "ks", "shininess", "kt", "q", "ior"};

std::vector<float> expand(const std::vector<double>& v, size_t n) {
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = float(v.size() == 1 ? v[0] : v[i]);
  return out;
}

class SurfacesNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    auto s = std::make_shared<SurfacesResource>();
    const auto iso = p.list("iso");
    const size_t n = iso.size();
    s->iso = expand(iso, n);
    s->kd = expand(p.list("kd"), n);
    s->ks = expand(p.list("ks"), n);
    s->shininess = expand(p.list("shininess"), n);
    s->kt = expand(p.list("kt"), n);
    s->q = expand(p.list("q"), n);
    s->ior = expand(p.list("ior"), n);
    const auto colors = p.tuples("color");
    for (size_t i = 0; i < n; ++i) {
      const Tuple c = colors.empty() ? Tuple{1, 1, 1} : colors[colors.size() == 1 ? 0 : i];
      s->color.push_back(glm::vec3(c[0], c[1], c[2]));
    }
    s->threshold = float(p.number("threshold"));
    s->units = p.text("units") == "raw" ? SurfacesResource::Units::Raw
                                        : SurfacesResource::Units::Normalized;
    ctx.setOutput("surfaces", s);
  }
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  const size_t count = p.list("iso").size();
  if (count > 8) diags.error(n.param("iso")->loc, n.id, "at most 8 isosurfaces per Surfaces node");
  for (const char* name : kPerSurface) {
    const size_t k = p.list(name).size();
    if (k != 1 && k != count)
      diags.error(n.param(name) ? n.param(name)->loc : n.loc, n.id,
                  std::string("'") + name + "' has " + std::to_string(k) + " values for " +
                      std::to_string(count) + " surfaces: give one value, or one per surface");
  }
  const size_t c = p.tuples("color").size();
  if (c > 1 && c != count)
    diags.error(n.param("color")->loc, n.id, "'color' needs one [r, g, b], or one per surface");
}

}  // namespace

NodeDecl surfacesDecl() {
  NodeDecl d;
  d.type = "Surfaces";
  d.category = NodeCategory::Resource;
  d.doc =
      "Isosurfaces, first to last, with the Phong material of each. A list with one value "
      "applies to every surface.";
  d.params = {
      required(listParam("iso", Value{}, "isovalues, in raw data units (see 'units')")),
      enumParam("units", "raw", {"raw", "normalized"},
                "raw: the volume's own values; normalized: 0..1 over the volume's window"),
      listParam("kd", 0.8, "diffuse reflectance", 0, 1),
      listParam("ks", 0.2, "specular reflectance", 0, 1),
      sliderRange(listParam("shininess", 20.0, "Phong exponent s of the specular lobe", 0, 1e7), 0,
                  200),
      listParam("kt", 0.5, "transmission weight", 0, 1),
      listParam("q", 10.0, "Phong exponent of the transmission lobe", 0, 1e7),
      listParam("ior", 1.0, "index of refraction (1: straight through)", 1e-3, 10),
      tuplesParam("color", Value{}, 3, "diffuse colour [[r, g, b], ...]; default white", 0, 1),
      floatParam("threshold", 0.1, "T of eq. 8: the lobe is cut where cos^s falls below T", 0, 1),
  };
  d.outputs = {{"surfaces", PortType::Surfaces, "the surface set"}};
  d.check = check;
  d.create = [] { return std::make_unique<SurfacesNode>(); };
  return d;
}

}  // namespace strata::nodes
