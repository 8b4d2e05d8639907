#pragma once
// Typed, read-only access to a node's effective parameters: what the user wrote, else the
// declared default. Values were checked against their declaration when the graph was loaded.
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "graph/graph.h"
#include "graph/node_decl.h"

namespace strata {

class ParamView {
 public:
  ParamView(const std::vector<ParamDecl>& decls, const std::vector<ParamSpec>& values)
      : decls_(&decls), values_(&values) {}

  const Value& get(const std::string& name) const;  // throws Error for an undeclared name
  bool isSet(const std::string& name) const;        // written by the user, or has a default

  double number(const std::string& name) const;  // Float or Int
  int64_t integer(const std::string& name) const;
  bool flag(const std::string& name) const;
  const std::string& text(const std::string& name) const;   // String, Path, Enum
  glm::vec3 vec3(const std::string& name) const;            // Vec3, or Color broadcast to RGB
  std::vector<double> list(const std::string& name) const;  // FloatList (a scalar is one item)
  std::vector<Tuple> tuples(const std::string& name) const;

  const std::vector<ParamDecl>& decls() const { return *decls_; }

 private:
  const std::vector<ParamDecl>* decls_;
  const std::vector<ParamSpec>* values_;
};

}  // namespace strata
