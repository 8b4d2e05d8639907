#pragma once
// strata bench GRAPH --scaling: each stochastic pass's GPU time as its sample count doubles, on
// full work (exec/chunked_work.h). The time must double with the count; a pass a driver cut
// short stays flat. What a figure measured at a high count can be trusted by.
#include <string>

#include "cli/session.h"
#include "graph/graph.h"

namespace strata::app {

struct ScalingOptions {
  std::string only;     // one pass (node id); "" = every stochastic pass
  int maxCount = 4096;  // the sweep doubles from 16 up to this
  int runs = 1;         // timed runs per count (median)
};

int runScaling(const Graph& g, GpuSession& session, const ScalingOptions& o);

}  // namespace strata::app
