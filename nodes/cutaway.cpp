// Cutaway: applies cut shapes to a volume. Its output is the volume again, carrying the cut, so
// every pass that reads the volume through it (FirstHit, and through FirstHit's hit bundle AO,
// the scattering layers; the LightCache) sees the same removal. Cutaways chain: each adds its
// shapes, combined its own way, for its own surfaces and light.
#include <algorithm>
#include <cmath>

#include "cut_bindings.h"
#include "cut_links.h"
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

class CutawayNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto vol = ctx.required<VolumeResource>("volume");
    const ParamView& p = ctx.params();
    auto set =
        vol->cut ? std::make_shared<cut::CutSet>(*vol->cut) : std::make_shared<cut::CutSet>();
    cut::Group g;
    g.combine =
        p.text("combine") == "intersection" ? cut::Combine::Intersection : cut::Combine::Union;
    g.physical = p.text("light") == "physical";
    g.caps = p.flag("caps");
    const auto only = p.list("only");
    if (!only.empty()) {
      g.surfaces = 0;
      for (double k : only) g.surfaces |= 1u << int(k);
    }
    for (const LinkInput& l : ctx.inputs("cuts")) {
      auto shape = std::dynamic_pointer_cast<const CutShapeResource>(l.value);
      if (!shape)
        ctx.fail("input 'cuts' carries an unexpected resource from '" + l.sourceNode + "'");
      g.shapes.push_back(shape->resolve(vol->box()));
    }
    if (auto surf = ctx.input<SurfacesResource>("surfaces")) {
      for (double k : only)
        if (int(k) >= surf->count())
          ctx.fail("'only' names surface " + std::to_string(int(k)) +
                   ", but the Surfaces linked "
                   "has " +
                   std::to_string(surf->count()) + " (valid: 0 to " +
                   std::to_string(surf->count() - 1) + ")");
      set->iso = normalizedIso(*vol, *surf);
    }
    set->groups.push_back(std::move(g));
    int shapes = 0;
    for (const auto& grp : set->groups) shapes += int(grp.shapes.size());
    if (shapes > kMaxCutShapes)
      ctx.fail("the cuts on this volume have " + std::to_string(shapes) + " shapes; at most " +
               std::to_string(kMaxCutShapes) + " can be applied");
    auto out = std::make_shared<VolumeResource>(*vol);
    out->cut = std::move(set);
    ctx.setOutput("volume", out);
  }
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  for (double k : p.list("only"))
    if (k < 0 || k != std::floor(k) || k > 7)
      diags.error(n.param("only")->loc, n.id,
                  "'only' holds surface indices (0 for the first surface of the Surfaces node, "
                  "up to 7); got " +
                      formatValue(k));
  const InputSpec* cuts = n.input("cuts");
  if (!cuts || cuts->links.empty())
    diags.error(n.loc, n.id,
                "a Cutaway needs at least one shape in 'cuts' (CutPlane, CutSphere, CutBox)");
}

}  // namespace

NodeDecl cutawayDecl() {
  NodeDecl d;
  d.type = "Cutaway";
  d.category = NodeCategory::Resource;
  d.doc =
      "Removes the shapes of 'cuts' from a volume, for every pass that reads the volume through "
      "it: passes link their 'volume' here. Chain Cutaways to cut different surfaces differently.";
  d.params = {
      enumParam("combine", "union", {"union", "intersection"},
                "how the shapes' removed regions combine: union removes what any shape removes; "
                "intersection only what all of them do"),
      listParam("only", Value{std::vector<double>{}},
                "the surfaces cut, by index in the Surfaces node (empty: all); the others stay "
                "whole (open the skin, keep the brain). Needs 'surfaces' linked",
                0, 7),
      enumParam("light", "physical", {"physical", "camera"},
                "physical: the material is gone for every ray, so light enters through the "
                "opening; camera: removed for the camera only, what remains is lit and shadowed "
                "as if nothing were cut"),
      boolParam("caps", true,
                "the cut face through a surface's inside is a surface of its own (its material, "
                "the shape's normal); off: the cut is open and what lies behind shows through"),
  };
  d.inputs = {
      inputPort("volume", {PortType::Volume}, "the volume to cut (a Volume, or another Cutaway)"),
      multiInput("cuts", {PortType::Cut}, "the shapes", {}),
      inputPort("surfaces", {PortType::Surfaces},
                "the Surfaces node the passes read: tells whose material a value is (needed "
                "with 'only')",
                false),
  };
  d.outputs = {{"volume", PortType::Volume, "the volume with the cut, for the passes"}};
  d.check = check;
  d.checkLinks = checkCutawayLinks;
  d.create = [] { return std::make_unique<CutawayNode>(); };
  return d;
}

}  // namespace strata::nodes
