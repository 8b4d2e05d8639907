#pragma once
// Shared by Scatter, FastScatter and Transmission: one shader (scatter.comp), three modes.
#include "graph/node_decl.h"

namespace strata::nodes {

enum class ScatterMode { Full = 0, Fast = 1, Transmission = 2 };

// The declaration all three share; each node file names and documents its own.
NodeDecl scatterFamilyDecl(ScatterMode mode);

}  // namespace strata::nodes
