#include "graph/registry.h"

#include "graph/diagnostics.h"

namespace strata {

void Registry::add(NodeDecl decl) {
  if (find(decl.type)) throw Error("internal: node type '" + decl.type + "' registered twice");
  decls_.push_back(std::move(decl));
}

const NodeDecl* Registry::find(const std::string& type) const {
  for (const auto& d : decls_)
    if (d.type == type) return &d;
  return nullptr;
}

std::vector<std::string> Registry::typeNames() const {
  std::vector<std::string> names;
  for (const auto& d : decls_) names.push_back(d.type);
  return names;
}

}  // namespace strata
