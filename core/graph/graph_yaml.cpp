#include "graph/graph_yaml.h"

#include <yaml-cpp/yaml.h>

#include "graph/graph_editor.h"
#include "graph/graph_yaml_values.h"

// Loading lives in graph_yaml_load.cpp, saving in graph_yaml_save.cpp, one value's parsing in
// graph_yaml_values.cpp; what is left here are the entry points that edit one value by text.

namespace strata {

std::string parseValueText(const std::string& text, const ParamDecl& decl, Value& out) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return "cannot read value '" + text + "': " + e.msg;
  }
  return parseValue(n, decl, out);
}

std::string applyOverride(Graph& g, const Registry& reg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find_first_of(".[");
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    return "--set expects node.param=value, got '" + assignment + "'";
  const std::string target = assignment.substr(0, eq);
  GraphEditor editor(std::move(g), reg);
  const std::string e = editor.setByName(target, assignment.substr(eq + 1));
  g = editor.graph();
  return e.empty() ? "" : "--set " + target + ": " + e;
}

}  // namespace strata
