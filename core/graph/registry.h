#pragma once
// The static set of node types. No plugins: nodes/ registers every built-in type at start-up.
#include <string>
#include <vector>

#include "graph/node_decl.h"

namespace strata {

class Registry {
 public:
  void add(NodeDecl decl);
  const NodeDecl* find(const std::string& type) const;
  std::vector<std::string> typeNames() const;
  const std::vector<NodeDecl>& all() const { return decls_; }

 private:
  std::vector<NodeDecl> decls_;
};

}  // namespace strata
