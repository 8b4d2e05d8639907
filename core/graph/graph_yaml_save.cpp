// Saving: a Graph to YAML text in the saver's own layout (see graph_yaml.h).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "base/atomic_file.h"
#include "graph/graph_yaml.h"
#include "graph/graph_yaml_values.h"

namespace strata {

namespace {

void emitNumber(YAML::Emitter& e, double d) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, d);
  std::string s(buf, r.ptr);
  e << s;
}

void emitValue(YAML::Emitter& e, const Value& v) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          e << YAML::Null;
        } else if constexpr (std::is_same_v<T, bool>) {
          e << x;
        } else if constexpr (std::is_same_v<T, int64_t>) {
          e << x;
        } else if constexpr (std::is_same_v<T, double>) {
          emitNumber(e, x);
        } else if constexpr (std::is_same_v<T, std::string>) {
          e << x;
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          e << YAML::Flow << YAML::BeginSeq;
          for (double d : x) emitNumber(e, d);
          e << YAML::EndSeq;
        } else {
          e << YAML::Flow << YAML::BeginSeq;
          for (const auto& t : x) {
            e << YAML::Flow << YAML::BeginSeq;
            for (double d : t) emitNumber(e, d);
            e << YAML::EndSeq;
          }
          e << YAML::EndSeq;
        }
      },
      v);
}

void emitParams(YAML::Emitter& e, const std::vector<ParamSpec>& params) {
  // Everything the user wrote goes back, defaults included: a value spelled out in the file
  // keeps its meaning even if a later version changes the default.
  for (const auto& p : params) {
    e << YAML::Key << p.name << YAML::Value;
    emitValue(e, p.value);
  }
}

}  // namespace

std::string valueText(const Value& v) {
  YAML::Emitter e;
  e << YAML::Flow;
  emitValue(e, v);
  return e.c_str();
}

std::string linkItemText(const Connection& c) {
  if (c.attrs.empty()) return c.from.text();
  YAML::Emitter e;
  e << YAML::Flow << YAML::BeginMap << YAML::Key << "input" << YAML::Value << c.from.text();
  emitParams(e, c.attrs);
  e << YAML::EndMap;
  return e.c_str();
}

std::string saveGraph(const Graph& g, const Registry& reg) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "strata" << YAML::Value << kGraphFormatVersion;
  e << YAML::Key << "name" << YAML::Value << g.name;
  e << YAML::Key << "nodes" << YAML::Value << YAML::BeginMap;
  for (const auto& n : g.nodes) {
    const NodeDecl* decl = reg.find(n.type);
    bool hasMulti = false;
    for (const auto& in : n.inputs)
      if (decl && decl->input(in.name) && decl->input(in.name)->multi) hasMulti = true;
    e << YAML::Key << n.id << YAML::Value;
    if (!hasMulti) e << YAML::Flow;
    e << YAML::BeginMap << YAML::Key << "type" << YAML::Value << n.type;
    emitParams(e, n.params);
    for (const auto& in : n.inputs) {
      const InputDecl* idecl = decl ? decl->input(in.name) : nullptr;
      e << YAML::Key << in.name << YAML::Value;
      if (idecl && idecl->multi) {
        // Links without attributes stay bare names, as users write them: [a, b.port].
        const bool bare = std::all_of(in.links.begin(), in.links.end(),
                                      [](const Connection& c) { return c.attrs.empty(); });
        if (bare) e << YAML::Flow;
        e << YAML::BeginSeq;
        for (const auto& c : in.links) {
          if (c.attrs.empty()) {
            e << c.from.text();
            continue;
          }
          e << YAML::Flow << YAML::BeginMap << YAML::Key << "input" << YAML::Value << c.from.text();
          emitParams(e, c.attrs);
          e << YAML::EndMap;
        }
        e << YAML::EndSeq;
      } else if (!in.links.empty()) {
        e << in.links.front().from.text();
      } else {
        e << YAML::Null;
      }
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (g.animation) e << YAML::Key << "animation" << YAML::Value << YAML::Load(g.animation->yaml);
  if (!g.editor.empty()) {
    e << YAML::Key << "editor" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "positions" << YAML::Value << YAML::BeginMap;
    for (const auto& p : g.editor) {
      e << YAML::Key << p.node << YAML::Value << YAML::Flow << YAML::BeginSeq;
      emitNumber(e, std::round(p.xy[0] * 10) / 10);
      emitNumber(e, std::round(p.xy[1] * 10) / 10);
      e << YAML::EndSeq;
    }
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void saveGraphFile(const Graph& g, const Registry& reg, const std::string& path) {
  writeTextAtomically(path, saveGraph(g, reg));
}

}  // namespace strata
