#include "graph/graph_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/atomic_file.h"
#include "graph/graph_editor.h"

namespace strata {

namespace {

SourceLoc locOf(const YAML::Node& n, const std::string& file) {
  const auto m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

bool toDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool toInt(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string rangeText(const ParamDecl& d) {
  std::ostringstream s;
  s.precision(9);
  s << "[" << d.min << ", " << d.max << "]";
  return s.str();
}

std::string checkRange(double x, const ParamDecl& d) {
  if (x < d.min || x > d.max) {
    std::ostringstream s;
    s.precision(9);
    s << "parameter '" << d.name << "' = " << x << " is out of range " << rangeText(d);
    return s.str();
  }
  return "";
}

std::string expect(const ParamDecl& d, const YAML::Node& n) {
  std::string what = toString(d.type);
  if (d.type == ParamType::TupleList)
    what = "list of [" + std::to_string(d.tupleSize) + " numbers] tuples";
  const bool vowel = std::string("aeiou").find(what[0]) != std::string::npos;
  return "parameter '" + d.name + "' expects " + (vowel ? "an " : "a ") + what + ", got " +
         describe(n);
}

std::string parseNumbers(const YAML::Node& n, const ParamDecl& d, std::vector<double>& out) {
  for (const auto& item : n) {
    double x;
    if (!toDouble(item, x)) return expect(d, n);
    if (auto e = checkRange(x, d); !e.empty()) return e;
    out.push_back(x);
  }
  return "";
}

}  // namespace

std::string parseValue(const YAML::Node& n, const ParamDecl& d, Value& out) {
  switch (d.type) {
    case ParamType::Bool: {
      bool b;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) return expect(d, n);
      out = b;
      return "";
    }
    case ParamType::Int: {
      int64_t i;
      if (!toInt(n, i)) return expect(d, n);
      if (auto e = checkRange(static_cast<double>(i), d); !e.empty()) return e;
      out = i;
      return "";
    }
    case ParamType::Float: {
      double x;
      if (!toDouble(n, x)) return expect(d, n);
      if (auto e = checkRange(x, d); !e.empty()) return e;
      out = x;
      return "";
    }
    case ParamType::String:
    case ParamType::Path:
      if (!n.IsScalar()) return expect(d, n);
      out = n.Scalar();
      return "";
    case ParamType::Enum: {
      if (!n.IsScalar()) return expect(d, n);
      for (const auto& c : d.choices)
        if (c == n.Scalar()) {
          out = c;
          return "";
        }
      return "parameter '" + d.name + "' has no choice '" + n.Scalar() + "'" +
             suggestion(n.Scalar(), d.choices);
    }
    case ParamType::Vec3:
    case ParamType::Color:
    case ParamType::FloatList: {
      if (n.IsScalar() && d.type != ParamType::Vec3) {
        double x;
        if (!toDouble(n, x)) return expect(d, n);
        if (auto e = checkRange(x, d); !e.empty()) return e;
        out = x;
        return "";
      }
      if (!n.IsSequence()) return expect(d, n);
      std::vector<double> v;
      if (auto e = parseNumbers(n, d, v); !e.empty()) return e;
      if ((d.type != ParamType::FloatList && v.size() != 3) || v.empty()) return expect(d, n);
      out = std::move(v);
      return "";
    }
    case ParamType::TupleList: {
      if (!n.IsSequence() || n.size() == 0) return expect(d, n);
      std::vector<Tuple> t;
      for (const auto& item : n) {
        if (!item.IsSequence() || static_cast<int>(item.size()) != d.tupleSize) return expect(d, n);
        Tuple x;
        if (auto e = parseNumbers(item, d, x); !e.empty()) return e;
        t.push_back(std::move(x));
      }
      out = std::move(t);
      return "";
    }
  }
  return "internal: unhandled parameter type";
}

namespace {

struct Loader {
  const std::string& file;
  const Registry& reg;
  Diagnostics& diags;

  void parseParamOrAttr(const std::vector<ParamDecl>& decls, const std::string& key,
                        const YAML::Node& val, const std::string& nodeId,
                        std::vector<ParamSpec>& into) {
    for (const auto& d : decls) {
      if (d.name != key) continue;
      Value v;
      if (auto e = parseValue(val, d, v); !e.empty())
        diags.error(locOf(val, file), nodeId, e);
      else
        into.push_back({key, std::move(v), locOf(val, file)});
      return;
    }
  }

  bool parseLink(const YAML::Node& n, const std::string& nodeId, const std::string& input,
                 LinkRef& out) {
    if (!n.IsScalar()) {
      diags.error(locOf(n, file), nodeId,
                  "input '" + input + "' expects a link 'node' or 'node.port', got " + describe(n));
      return false;
    }
    auto l = LinkRef::parse(n.Scalar());
    if (!l) {
      diags.error(locOf(n, file), nodeId,
                  "input '" + input + "': '" + n.Scalar() +
                      "' is not a link (write 'node' or 'node.port'; ids use letters, digits, _ "
                      "and -)");
      return false;
    }
    out = *l;
    out.loc = locOf(n, file);
    return true;
  }

  void parseInput(const InputDecl& in, const YAML::Node& val, NodeSpec& node) {
    InputSpec spec{in.name, {}, locOf(val, file)};
    if (!in.multi) {
      Connection c;
      if (parseLink(val, node.id, in.name, c.from)) spec.links.push_back(std::move(c));
      node.inputs.push_back(std::move(spec));
      return;
    }
    if (!val.IsSequence()) {
      diags.error(locOf(val, file), node.id,
                  "input '" + in.name + "' expects a list of links, got " + describe(val));
      return;
    }
    std::vector<std::string> attrNames{"input"};
    for (const auto& p : in.linkParams) attrNames.push_back(p.name);
    for (const auto& item : val) {
      Connection c;
      if (item.IsMap()) {
        bool haveLink = false;
        for (const auto& kv : item) {
          const std::string key = kv.first.Scalar();
          if (key == "input") {
            haveLink = parseLink(kv.second, node.id, in.name, c.from);
            if (!haveLink) c.from.loc = locOf(kv.second, file);
          } else if (std::any_of(in.linkParams.begin(), in.linkParams.end(),
                                 [&](auto& p) { return p.name == key; })) {
            parseParamOrAttr(in.linkParams, key, kv.second, node.id, c.attrs);
          } else {
            diags.error(locOf(kv.first, file), node.id,
                        "'" + in.name + "' entry has no attribute '" + key + "'" +
                            suggestion(key, attrNames));
          }
        }
        if (!haveLink && !item["input"]) {
          diags.error(locOf(item, file), node.id,
                      "'" + in.name + "' entry needs 'input: node.port'");
          continue;
        }
        if (!haveLink) continue;
      } else if (!parseLink(item, node.id, in.name, c.from)) {
        continue;
      }
      spec.links.push_back(std::move(c));
    }
    node.inputs.push_back(std::move(spec));
  }

  void parseNode(const std::string& id, const YAML::Node& body, Graph& g) {
    NodeSpec node;
    node.id = id;
    node.loc = locOf(body, file);
    if (!LinkRef::parse(id) || id.find('.') != std::string::npos) {
      diags.error(node.loc, id, "node ids use letters, digits, _ and -");
      return;
    }
    if (!body.IsMap()) {
      diags.error(node.loc, id, "a node is a map with at least 'type', got " + describe(body));
      return;
    }
    const YAML::Node typeNode = body["type"];
    if (!typeNode || !typeNode.IsScalar()) {
      diags.error(node.loc, id, "missing 'type'" + suggestion("", reg.typeNames()));
      return;
    }
    node.type = typeNode.Scalar();
    const NodeDecl* decl = reg.find(node.type);
    if (!decl) {
      diags.error(locOf(typeNode, file), id,
                  "unknown node type '" + node.type + "'" + suggestion(node.type, reg.typeNames()));
      g.nodes.push_back(std::move(node));
      return;
    }
    std::vector<std::string> keys;
    for (const auto& p : decl->params) keys.push_back(p.name);
    for (const auto& i : decl->inputs) keys.push_back(i.name);
    std::vector<std::string> seen;
    for (const auto& kv : body) {
      const std::string key = kv.first.Scalar();
      // yaml-cpp keeps duplicate keys silently; a second value would be ignored just as silently.
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        diags.error(locOf(kv.first, file), id, "key '" + key + "' is given twice");
        continue;
      }
      seen.push_back(key);
      if (key == "type") continue;
      if (decl->param(key)) {
        parseParamOrAttr(decl->params, key, kv.second, id, node.params);
      } else if (const InputDecl* in = decl->input(key)) {
        parseInput(*in, kv.second, node);
      } else {
        diags.error(locOf(kv.first, file), id,
                    node.type + " has no parameter or input '" + key + "'" + suggestion(key, keys));
      }
    }
    g.nodes.push_back(std::move(node));
  }

  void parseEditor(const YAML::Node& ed, Graph& g) {
    const YAML::Node pos = ed["positions"];
    if (!pos || !pos.IsMap()) return;
    for (const auto& kv : pos) {
      const auto& v = kv.second;
      double x, y;
      if (v.IsSequence() && v.size() == 2 && toDouble(v[0], x) && toDouble(v[1], y))
        g.editor.push_back({kv.first.Scalar(), {x, y}});
    }
  }

  Graph parse(const std::string& text) {
    Graph g;
    g.file = file;
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      diags.error({file, e.mark.line + 1, e.mark.column + 1}, "", "malformed YAML: " + e.msg);
      return g;
    }
    if (!root.IsMap()) {
      diags.error({file, 1, 1}, "", "a graph file is a YAML map with 'strata', 'name' and 'nodes'");
      return g;
    }
    const YAML::Node ver = root["strata"];
    int64_t version = 0;
    if (!ver || !toInt(ver, version)) {
      diags.error({file, 1, 1}, "",
                  "missing format version: the file must start with 'strata: " +
                      std::to_string(kGraphFormatVersion) + "'");
    } else if (version != kGraphFormatVersion) {
      diags.error(locOf(ver, file), "",
                  "graph format version " + std::to_string(version) +
                      " is not supported (this strata reads version " +
                      std::to_string(kGraphFormatVersion) + ")");
    }
    g.version = static_cast<int>(version);
    if (auto n = root["name"]; n && n.IsScalar()) g.name = n.Scalar();
    if (g.name.empty()) g.name = std::filesystem::path(file).stem().string();
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      if (key != "strata" && key != "name" && key != "nodes" && key != "editor")
        diags.error(locOf(kv.first, file), "",
                    "unknown top-level key '" + key + "'" +
                        suggestion(key, {"strata", "name", "nodes", "editor"}));
    }
    const YAML::Node nodes = root["nodes"];
    if (!nodes || !nodes.IsMap()) {
      diags.error(locOf(root, file), "", "'nodes' must be a map of node id to node");
      return g;
    }
    for (const auto& kv : nodes) {
      const std::string id = kv.first.Scalar();
      if (g.find(id)) {
        diags.error(locOf(kv.first, file), id, "node id used twice");
        continue;
      }
      parseNode(id, kv.second, g);
    }
    if (auto ed = root["editor"]; ed && ed.IsMap()) parseEditor(ed, g);
    return g;
  }
};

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

Graph parseGraph(const std::string& text, const std::string& file, const Registry& reg,
                 Diagnostics& diags) {
  Loader l{file, reg, diags};
  return l.parse(text);
}

Graph loadGraphFile(const std::string& path, const Registry& reg, Diagnostics& diags) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diags.error({path, 0, 0}, "", "cannot open graph file (does it exist?)");
    Graph g;
    g.file = path;
    return g;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseGraph(ss.str(), path, reg, diags);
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
