// Loading: YAML text to a Graph, every problem a diagnostic with file, line and column.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graph/graph_animation.h"
#include "graph/graph_yaml.h"
#include "graph/graph_yaml_values.h"

namespace strata {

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
      if (key != "strata" && key != "name" && key != "nodes" && key != "editor" &&
          key != "animation")
        diags.error(locOf(kv.first, file), "",
                    "unknown top-level key '" + key + "'" +
                        suggestion(key, {"strata", "name", "nodes", "editor", "animation"}));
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
    // Tracks name nodes and parameters: they are checked once the nodes have loaded cleanly.
    if (auto an = root["animation"]; an && diags.ok()) parseAnimation(an, file, reg, g, diags);
    return g;
  }
};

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

}  // namespace strata
