#include "cut_links.h"

#include <vector>

#include "graph/diagnostics.h"
#include "graph/graph.h"
#include "graph/param_view.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

// The Cutaways from a node's `volume` input back to the Volume, nearest first.
std::vector<const NodeSpec*> cutChain(const NodeSpec& n, const NodeDecl::Upstream& up) {
  std::vector<const NodeSpec*> chain;
  const NodeSpec* v = up(n, "volume");
  while (v && v->type == "Cutaway" && chain.size() < 64) {
    chain.push_back(v);
    v = up(*v, "volume");
  }
  return chain;
}

const SourceLoc& linkLoc(const NodeSpec& n, const std::string& input) {
  const InputSpec* in = n.input(input);
  return in && !in->links.empty() ? in->links.front().from.loc : n.loc;
}

}  // namespace

void checkCutawayLinks(const NodeSpec& n, const ParamView& p, const NodeDecl::Upstream& up,
                       Diagnostics& diags) {
  const auto only = p.list("only");
  const NodeSpec* surf = up(n, "surfaces");
  if (!surf) {
    if (!only.empty())
      diags.error(n.param("only")->loc, n.id,
                  "'only' cuts some surfaces and keeps others: link 'surfaces' to the Surfaces "
                  "node the passes read, so the cut can tell whose material a value is");
    return;
  }
  const NodeDecl* d = builtinRegistry().find(surf->type);
  if (!d || !d->param("iso")) return;
  const size_t count = ParamView(d->params, surf->params).list("iso").size();
  for (double k : only)
    if (k >= 0 && size_t(k) >= count)
      diags.error(n.param("only")->loc, n.id,
                  "'only' names surface " + std::to_string(int(k)) + ", but Surfaces '" + surf->id +
                      "' has " + std::to_string(count) + " (valid: 0 to " +
                      std::to_string(int(count) - 1) + ")");
}

void checkFirstHitCuts(const NodeSpec& n, const NodeDecl::Upstream& up, Diagnostics& diags) {
  const NodeSpec* surf = up(n, "surfaces");
  for (const NodeSpec* c : cutChain(n, up)) {
    const NodeSpec* cs = up(*c, "surfaces");
    if (cs && surf && cs != surf)
      diags.error(linkLoc(*c, "surfaces"), c->id,
                  "the cut reads Surfaces '" + cs->id + "', but FirstHit '" + n.id +
                      "' finds those of '" + surf->id + "': link both to the same Surfaces node");
  }
}

void checkLightCacheCut(const NodeSpec& n, const NodeDecl::Upstream& up, Diagnostics& diags) {
  const NodeSpec* cache = up(n, "light_cache");
  const NodeSpec* hit = up(n, "hit");
  if (!cache || !hit || hit->type != "FirstHit") return;
  const NodeSpec* cacheVol = up(*cache, "volume");
  const NodeSpec* hitVol = up(*hit, "volume");
  if (!cacheVol || !hitVol || cacheVol == hitVol) return;
  if (cutChain(*cache, up).empty() && cutChain(*hit, up).empty()) return;
  diags.error(linkLoc(*cache, "volume"), cache->id,
              "the light cache reads volume '" + cacheVol->id + "', but FirstHit '" + hit->id +
                  "' reads '" + hitVol->id +
                  "' and a cut lies on one of the ways: link the "
                  "cache's 'volume' to '" +
                  hitVol->id + "' so light and camera see the same cut");
}

}  // namespace strata::nodes
