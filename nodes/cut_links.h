#pragma once
// Validation of how cuts are wired, before anything renders: a Cutaway's surface indices against
// the Surfaces node it names, and every pass of a stack reading the volume through the same
// cut (FirstHit's surfaces the Cutaway's; a LightCache's volume FirstHit's).
#include "graph/node_decl.h"

namespace strata::nodes {

void checkCutawayLinks(const NodeSpec& n, const ParamView& p, const NodeDecl::Upstream& up,
                       Diagnostics& diags);
// For FirstHit: each Cutaway on its volume's way in that names surfaces names FirstHit's.
void checkFirstHitCuts(const NodeSpec& n, const NodeDecl::Upstream& up, Diagnostics& diags);
// For a scattering pass with a light cache: the cache reads the volume FirstHit reads, when a
// cut is on either way (otherwise the light would see another cut than the camera).
void checkLightCacheCut(const NodeSpec& n, const NodeDecl::Upstream& up, Diagnostics& diags);

}  // namespace strata::nodes
