#pragma once
// One parameter value read from a yaml-cpp node against its declaration, and the small helpers
// the loader shares with it. Internal to the graph_yaml*.cpp files.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

#include "graph/diagnostics.h"
#include "graph/graph.h"
#include "graph/node_decl.h"
#include "graph/value.h"

namespace strata {

SourceLoc locOf(const YAML::Node& n, const std::string& file);
std::string describe(const YAML::Node& n);        // "'x'", "a list", "a map", "nothing"
bool toDouble(const YAML::Node& n, double& out);  // finite numbers only
bool toInt(const YAML::Node& n, int64_t& out);
// "" or what is wrong ("parameter 'kd' expects a float, got 'x'").
std::string parseValue(const YAML::Node& n, const ParamDecl& d, Value& out);

// The saver's text for one value, in flow style ("0.5", "[1, 0, 0]", "'a b'"), and for one
// entry of a list input ("beauty.diffuse", "{input: ao, mode: multiply}"). graph_yaml_save.cpp.
std::string valueText(const Value& v);
std::string linkItemText(const Connection& c);

}  // namespace strata
