// Scatter: the paper's full scattering pass, between the first surface and surface `to`.
#include "nodes.h"
#include "scatter_common.h"

namespace strata::nodes {

NodeDecl scatterDecl() {
  NodeDecl d = scatterFamilyDecl(ScatterMode::Full);
  d.type = "Scatter";
  d.doc =
      "A transmitted ray leaves the first surface in a Phong lobe (kt, q) around the refracted "
      "(ior) or straight direction, is attenuated by the transfer function to surface 'to', "
      "reflects into its hemisphere and is traced, attenuated, out to the environment.";
  return d;
}

}  // namespace strata::nodes
