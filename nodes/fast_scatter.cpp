// FastScatter: Scatter's first leg; the way out is the squared attenuation and one lookup.
#include "nodes.h"
#include "scatter_common.h"

namespace strata::nodes {

NodeDecl fastScatterDecl() {
  NodeDecl d = scatterFamilyDecl(ScatterMode::Fast);
  d.type = "FastScatter";
  d.doc =
      "Scatter's first leg to surface 'to'; instead of tracing the way out, the attenuation "
      "gathered so far is squared and the environment read in the mirrored direction.";
  return d;
}

}  // namespace strata::nodes
