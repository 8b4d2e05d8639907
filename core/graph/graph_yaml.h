#pragma once
// Graph files: YAML, versioned (`strata: 1`), human-edited.
#include <string>

#include "graph/diagnostics.h"
#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

// Problems go to `diags`; the returned graph holds whatever could be read.
Graph loadGraphFile(const std::string& path, const Registry& reg, Diagnostics& diags);
Graph parseGraph(const std::string& text, const std::string& file, const Registry& reg,
                 Diagnostics& diags);

// Writes only what differs from the declared defaults; node order and editor positions kept.
std::string saveGraph(const Graph& g, const Registry& reg);
// Atomic: a temporary file beside the target, then a rename. Throws Error.
void saveGraphFile(const Graph& g, const Registry& reg, const std::string& path);

// Parses one value written as YAML text (`0.5`, `[1, 0, 0]`) against its declaration;
// used by `--set node.param=value` and the editor. Returns "" or the error.
std::string parseValueText(const std::string& text, const ParamDecl& decl, Value& out);

// Applies `node.param=value` to a graph, with the same checks as loading.
std::string applyOverride(Graph& g, const Registry& reg, const std::string& assignment);

}  // namespace strata
