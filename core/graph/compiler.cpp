#include "graph/compiler.h"

#include <algorithm>
#include <functional>

#include "graph/param_view.h"

namespace strata {

namespace {

std::string acceptsText(const InputDecl& in) {
  std::string s;
  for (size_t i = 0; i < in.accepts.size(); ++i)
    s += (i ? (i + 1 == in.accepts.size() ? " or " : ", ") : "") +
         std::string(toString(in.accepts[i]));
  return s;
}

std::vector<std::string> outputNames(const NodeDecl& d) {
  std::vector<std::string> v;
  for (const auto& o : d.outputs) v.push_back(o.name);
  return v;
}

}  // namespace

CompiledGraph compileGraph(const Graph& g, const Registry& reg, Diagnostics& diags,
                           const CompileOptions& options) {
  CompiledGraph out;
  const int n = static_cast<int>(g.nodes.size());
  std::vector<CompiledNode> all(n);
  std::vector<std::vector<int>> deps(n);
  std::vector<std::string> ids;
  for (const auto& node : g.nodes) ids.push_back(node.id);
  const size_t errorsBefore = diags.items().size();

  for (int i = 0; i < n; ++i) {
    const NodeSpec& node = g.nodes[i];
    const NodeDecl* decl = reg.find(node.type);
    all[i].node = i;
    all[i].decl = decl;
    if (!decl) {
      // The loader reported it already when the graph came from a file; say it once here
      // for graphs built in memory.
      if (node.loc.line == 0)
        diags.error(
            node.loc, node.id,
            "unknown node type '" + node.type + "'" + suggestion(node.type, reg.typeNames()));
      continue;
    }
    for (const auto& p : decl->params)
      if (p.required && !node.param(p.name))
        diags.error(node.loc, node.id,
                    "missing required parameter '" + p.name + "' (" + p.doc + ")");
    for (const auto& in : node.inputs)
      if (!decl->input(in.name)) {
        std::vector<std::string> names;
        for (const auto& d : decl->inputs) names.push_back(d.name);
        diags.error(in.loc, node.id,
                    node.type + " has no input '" + in.name + "'" + suggestion(in.name, names));
      }
    all[i].inputs.resize(decl->inputs.size());
    for (size_t k = 0; k < decl->inputs.size(); ++k) {
      const InputDecl& in = decl->inputs[k];
      const InputSpec* spec = node.input(in.name);
      if (!spec || spec->links.empty()) {
        if (in.required)
          diags.error(node.loc, node.id,
                      "missing required input '" + in.name + "' (expects " + acceptsText(in) + ")");
        continue;
      }
      for (const auto& c : spec->links) {
        const int src = g.indexOf(c.from.node);
        if (src < 0) {
          diags.error(c.from.loc, node.id,
                      "input '" + in.name + "' links to unknown node '" + c.from.node + "'" +
                          suggestion(c.from.node, ids));
          continue;
        }
        const NodeDecl* sdecl = reg.find(g.nodes[src].type);
        if (!sdecl) continue;
        int port = 0;
        if (!c.from.port.empty()) {
          port = sdecl->outputIndex(c.from.port);
          if (port < 0) {
            diags.error(c.from.loc, node.id,
                        "input '" + in.name + "': " + sdecl->type + " '" + c.from.node +
                            "' has no output '" + c.from.port + "'" +
                            suggestion(c.from.port, outputNames(*sdecl)));
            continue;
          }
        }
        if (sdecl->outputs.empty()) {
          diags.error(c.from.loc, node.id,
                      "input '" + in.name + "': " + sdecl->type + " '" + c.from.node +
                          "' has no outputs to link from");
          continue;
        }
        const PortType t = sdecl->outputs[port].type;
        if (!in.accepts_(t)) {
          diags.error(c.from.loc, node.id,
                      "input '" + in.name + "' expects " + acceptsText(in) + ", but '" +
                          c.from.text() + "' is " + toString(t));
          continue;
        }
        all[i].inputs[k].push_back({src, port, t, &c});
        deps[i].push_back(src);
      }
    }
    if (decl->check) decl->check(node, ParamView(decl->params, node.params), diags);
  }

  // Cycles: depth-first search, naming the nodes on the first cycle found.
  std::vector<int> state(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<int> stack;
  bool cyclic = false;
  std::function<void(int)> visit = [&](int v) {
    if (cyclic) return;
    state[v] = 1;
    stack.push_back(v);
    for (int d : deps[v]) {
      if (cyclic) return;
      if (state[d] == 1) {
        std::string path;
        auto it = std::find(stack.begin(), stack.end(), d);
        for (; it != stack.end(); ++it) path += g.nodes[*it].id + " -> ";
        path += g.nodes[d].id;
        diags.error(g.nodes[d].loc, g.nodes[d].id, "cycle: " + path);
        cyclic = true;
        return;
      }
      if (state[d] == 0) visit(d);
    }
    stack.pop_back();
    state[v] = 2;
  };
  for (int i = 0; i < n && !cyclic; ++i)
    if (state[i] == 0) visit(i);

  // Checks that look upstream, only on graphs whose links are sound.
  if (diags.items().size() == errorsBefore) {
    const NodeDecl::Upstream upstream = [&](const NodeSpec& n,
                                            const std::string& input) -> const NodeSpec* {
      const InputSpec* in = n.input(input);
      if (!in || in->links.empty()) return nullptr;
      return g.find(in->links.front().from.node);
    };
    for (int i = 0; i < n; ++i)
      if (all[i].decl && all[i].decl->checkLinks)
        all[i].decl->checkLinks(g.nodes[i], ParamView(all[i].decl->params, g.nodes[i].params),
                                upstream, diags);
  }

  bool anyOutput = false;
  for (int i = 0; i < n; ++i)
    if (all[i].decl && all[i].decl->category == NodeCategory::Output) anyOutput = true;
  if (!anyOutput && n > 0 && options.requireOutput)
    diags.error({g.file, 0, 0}, "", "the graph has no Output node, so nothing would be rendered");

  if (diags.items().size() != errorsBefore) return out;

  // Reachability from outputs, then a topological order that keeps file order among peers.
  std::vector<char> reached(n, 0);
  std::function<void(int)> mark = [&](int v) {
    if (reached[v]) return;
    reached[v] = 1;
    for (int d : deps[v]) mark(d);
  };
  for (int i = 0; i < n; ++i)
    if (all[i].decl->category == NodeCategory::Output) mark(i);
  for (const auto& id : options.roots)
    if (const int i = g.indexOf(id); i >= 0) mark(i);
  std::vector<char> placed(n, 0);
  std::function<void(int)> place = [&](int v) {
    if (placed[v]) return;
    placed[v] = 1;
    for (int d : deps[v]) place(d);
    out.order.push_back(std::move(all[v]));
  };
  for (int i = 0; i < n; ++i) {
    if (reached[i])
      place(i);
    else
      out.pruned.push_back(g.nodes[i].id);
  }
  out.ok = true;
  return out;
}

}  // namespace strata
