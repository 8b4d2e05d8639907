#pragma once
// `strata bench GRAPH --tradeoff`: for each stochastic pass, and for the composite, sweep the
// sample counts and measure GPU time against error from a converged reference, with bias and
// variance separated over several seeds. Writes CSV, a Markdown table and a log–log plot.
#include <string>

#include "cli/session.h"
#include "graph/graph.h"

namespace strata::app {

struct TradeoffOptions {
  std::string outDir;       // tradeoff.csv, tradeoff.md, tradeoff.png
  std::string reference;    // an EXR of the graph (strata render at high quality); "" = render one
  int maxCount = 64;        // counts 1, 2, 4, ... up to this
  int seeds = 4;            // independent estimates per count (bias and variance)
  int referenceCount = 0;   // samples per pass of the rendered reference (0: 4 × maxCount)
  int referencePasses = 8;  // accumulation passes for it
  std::string only;         // one pass's node id: sweep only it
  bool samplers = false;    // every estimator × random source of passes that offer them
  // A twin of every curve of a pass with a light_cache input that reads its way out from a
  // LightCache built from the pass's own volume, transfer function and environment (default
  // settings); the cache's build time is counted in full in every point.
  bool lightCache = false;
  bool denoised = false;  // beside each layer's curve, the same layer through a Denoise
};

int runTradeoff(const Graph& g, GpuSession& session, const TradeoffOptions& o);

}  // namespace strata::app
