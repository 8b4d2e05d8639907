// Transmission: light from behind, seen through the whole attenuating volume (backlit layers).
#include "nodes.h"
#include "scatter_common.h"

namespace strata::nodes {

NodeDecl transmissionDecl() {
  NodeDecl d = scatterFamilyDecl(ScatterMode::Transmission);
  d.type = "Transmission";
  d.doc =
      "Rays transmitted from the first surface (lobe kt, q, ior) through the whole volume, "
      "attenuated by the transfer function, to the environment behind: backlit translucency.";
  return d;
}

}  // namespace strata::nodes
