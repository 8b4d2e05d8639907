#pragma once
// Turns a graph into an execution order without touching GL: checks links and their types,
// required inputs and cycles, then keeps only what an Output reaches (Filament-style culling).
#include <string>
#include <vector>

#include "graph/diagnostics.h"
#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

struct ResolvedLink {
  int source = -1;        // index into Graph::nodes
  int sourceOutput = -1;  // index into the source's NodeDecl::outputs
  PortType type{};
  const Connection* connection = nullptr;
};

struct CompiledNode {
  int node = -1;  // index into Graph::nodes
  const NodeDecl* decl = nullptr;
  std::vector<std::vector<ResolvedLink>> inputs;  // one list per InputDecl, in declared order
};

struct CompiledGraph {
  std::vector<CompiledNode> order;  // topological, reachable from an Output
  std::vector<std::string> pruned;  // ids of nodes that no Output reaches
  bool ok = false;
};

// What a compile keeps. Batch runs keep what an Output reaches; the editor also keeps the node
// its viewport shows and accepts a graph that has no Output yet.
struct CompileOptions {
  std::vector<std::string> roots;  // extra nodes to keep, with everything upstream of them
  bool requireOutput = true;
};

CompiledGraph compileGraph(const Graph& g, const Registry& reg, Diagnostics& diags,
                           const CompileOptions& options = {});

}  // namespace strata
