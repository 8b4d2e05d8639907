#include "graph/graph_editor.h"

#include <algorithm>
#include <cctype>

#include "graph/diagnostics.h"
#include "graph/graph_yaml.h"

namespace strata {

namespace {

std::vector<std::string> ids(const Graph& g) {
  std::vector<std::string> v;
  for (const auto& n : g.nodes) v.push_back(n.id);
  return v;
}

template <typename T>
std::vector<std::string> names(const std::vector<T>& decls) {
  std::vector<std::string> v;
  for (const auto& d : decls) v.push_back(d.name);
  return v;
}

}  // namespace

const NodeDecl* GraphEditor::declOf(const std::string& id, std::string& error) const {
  const NodeSpec* n = graph_.find(id);
  if (!n) {
    error = "no node '" + id + "'" + suggestion(id, ids(graph_));
    return nullptr;
  }
  const NodeDecl* d = reg_->find(n->type);
  if (!d) error = "node '" + id + "' has an unknown type '" + n->type + "'";
  return d;
}

std::string GraphEditor::commit(Graph next, const std::string& ownKey) {
  const std::string& mergeKey = groupKey_.empty() ? ownKey : groupKey_;
  const bool merge = !mergeKey.empty() && !undo_.empty() && undo_.back().mergeKey == mergeKey &&
                     undo_.back().revision == revision_ && redo_.empty();
  if (!merge) undo_.push_back({graph_, mergeKey, 0});
  redo_.clear();
  graph_ = std::move(next);
  revision_ = nextRevision_++;
  undo_.back().revision = revision_;
  return "";
}

bool GraphEditor::undo() {
  if (undo_.empty()) return false;
  Step s = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({graph_, "", revision_});
  graph_ = std::move(s.before);
  revision_ = undo_.empty() ? 0 : undo_.back().revision;
  return true;
}

bool GraphEditor::redo() {
  if (redo_.empty()) return false;
  Step s = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({graph_, "", s.revision});
  graph_ = std::move(s.before);
  revision_ = s.revision;
  return true;
}

std::string GraphEditor::addNode(const std::string& type, const std::string& id,
                                 std::array<double, 2> xy) {
  if (!reg_->find(type))
    return "unknown node type '" + type + "'" + suggestion(type, reg_->typeNames());
  if (!LinkRef::parse(id) || id.find('.') != std::string::npos)
    return "'" + id + "' is not a node id (letters, digits, _ and -)";
  if (graph_.find(id)) return "a node '" + id + "' exists already";
  Graph next = graph_;
  NodeSpec n;
  n.id = id;
  n.type = type;
  next.nodes.push_back(std::move(n));
  next.editor.push_back({id, xy});
  return commit(std::move(next), "");
}

std::string GraphEditor::removeNode(const std::string& id) {
  if (!graph_.find(id)) return "no node '" + id + "'" + suggestion(id, ids(graph_));
  Graph next = graph_;
  next.nodes.erase(next.nodes.begin() + next.indexOf(id));
  for (auto& n : next.nodes)
    for (auto& in : n.inputs)
      std::erase_if(in.links, [&](const Connection& c) { return c.from.node == id; });
  for (auto& n : next.nodes)
    std::erase_if(n.inputs, [](const InputSpec& in) { return in.links.empty(); });
  std::erase_if(next.editor, [&](const EditorPosition& p) { return p.node == id; });
  return commit(std::move(next), "");
}

std::string GraphEditor::renameNode(const std::string& id, const std::string& newId) {
  if (!graph_.find(id)) return "no node '" + id + "'" + suggestion(id, ids(graph_));
  if (!LinkRef::parse(newId) || newId.find('.') != std::string::npos)
    return "'" + newId + "' is not a node id (letters, digits, _ and -)";
  if (graph_.find(newId)) return "a node '" + newId + "' exists already";
  Graph next = graph_;
  next.find(id)->id = newId;
  for (auto& n : next.nodes)
    for (auto& in : n.inputs)
      for (auto& c : in.links)
        if (c.from.node == id) c.from.node = newId;
  for (auto& p : next.editor)
    if (p.node == id) p.node = newId;
  return commit(std::move(next), "");
}

std::string GraphEditor::canConnect(const std::string& node, const std::string& input,
                                    const std::string& from) const {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  const InputDecl* in = d->input(input);
  if (!in) return d->type + " has no input '" + input + "'" + suggestion(input, names(d->inputs));
  auto link = LinkRef::parse(from);
  if (!link) return "'" + from + "' is not a link (node or node.port)";
  const NodeDecl* sd = declOf(link->node, err);
  if (!sd) return err;
  const int port = link->port.empty() ? 0 : sd->outputIndex(link->port);
  if (port < 0 || sd->outputs.empty())
    return sd->type + " '" + link->node + "' has no output '" + link->port + "'" +
           suggestion(link->port, names(sd->outputs));
  const PortType t = sd->outputs[port].type;
  if (!in->accepts_(t)) {
    std::string want;
    for (PortType a : in->accepts) want += std::string(want.empty() ? "" : " or ") + toString(a);
    return "'" + input + "' takes " + want + ", not " + toString(t);
  }
  if (link->node == node) return "a node cannot feed itself";
  // A cycle would appear when `node` is already upstream of the source.
  std::vector<std::string> stack{link->node}, seen;
  while (!stack.empty()) {
    const std::string id = stack.back();
    stack.pop_back();
    if (id == node)
      return "this link would close a cycle (" + node + " already feeds " + link->node + ")";
    if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
    seen.push_back(id);
    if (const NodeSpec* n = graph_.find(id))
      for (const auto& i : n->inputs)
        for (const auto& c : i.links) stack.push_back(c.from.node);
  }
  return "";
}

std::string GraphEditor::connect(const std::string& node, const std::string& input,
                                 const std::string& from) {
  if (auto e = canConnect(node, input, from); !e.empty()) return e;
  const InputDecl* in = reg_->find(graph_.find(node)->type)->input(input);
  Graph next = graph_;
  InputSpec& spec = next.find(node)->inputRef(input);
  Connection c;
  c.from = *LinkRef::parse(from);
  if (in->multi)
    spec.links.push_back(std::move(c));
  else
    spec.links = {std::move(c)};
  return commit(std::move(next), "");
}

std::string GraphEditor::disconnect(const std::string& node, const std::string& input, int index) {
  const NodeSpec* n = graph_.find(node);
  if (!n) return "no node '" + node + "'" + suggestion(node, ids(graph_));
  const InputSpec* in = n->input(input);
  if (!in || index < 0 || index >= int(in->links.size()))
    return "node '" + node + "' has no link " + std::to_string(index) + " on input '" + input + "'";
  Graph next = graph_;
  NodeSpec* m = next.find(node);
  InputSpec& spec = m->inputRef(input);
  spec.links.erase(spec.links.begin() + index);
  if (spec.links.empty()) m->removeInput(input);
  return commit(std::move(next), "");
}

std::string GraphEditor::setParam(const std::string& node, const std::string& param,
                                  const std::string& text) {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  const ParamDecl* p = d->param(param);
  if (!p)
    return d->type + " has no parameter '" + param + "'" + suggestion(param, names(d->params));
  Value v;
  if (auto e = parseValueText(text, *p, v); !e.empty()) return e;
  Graph next = graph_;
  next.find(node)->setParam(param, std::move(v));
  return commit(std::move(next), "param:" + node + "." + param);
}

std::string GraphEditor::resetParam(const std::string& node, const std::string& param) {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  if (!d->param(param))
    return d->type + " has no parameter '" + param + "'" + suggestion(param, names(d->params));
  Graph next = graph_;
  if (!next.find(node)->removeParam(param)) return "";  // already the default: nothing to undo
  return commit(std::move(next), "");
}

std::string GraphEditor::setLinkAttr(const std::string& node, const std::string& input, int index,
                                     const std::string& attr, const std::string& text) {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  const InputDecl* in = d->input(input);
  const InputSpec* spec = graph_.find(node)->input(input);
  if (!in || !spec || index < 0 || index >= int(spec->links.size()))
    return "node '" + node + "' has no link " + std::to_string(index) + " on input '" + input + "'";
  const ParamDecl* p = nullptr;
  for (const auto& lp : in->linkParams)
    if (lp.name == attr) p = &lp;
  if (!p)
    return "'" + input + "' links have no attribute '" + attr + "'" +
           suggestion(attr, names(in->linkParams));
  Value v;
  if (auto e = parseValueText(text, *p, v); !e.empty()) return e;
  Graph next = graph_;
  auto& attrs = next.find(node)->inputRef(input).links[index].attrs;
  auto it =
      std::find_if(attrs.begin(), attrs.end(), [&](const ParamSpec& a) { return a.name == attr; });
  if (it == attrs.end())
    attrs.push_back({attr, std::move(v), {}});
  else
    it->value = std::move(v);
  return commit(std::move(next),
                "attr:" + node + "." + input + "." + std::to_string(index) + "." + attr);
}

std::string GraphEditor::resetLinkAttr(const std::string& node, const std::string& input, int index,
                                       const std::string& attr) {
  const NodeSpec* n = graph_.find(node);
  const InputSpec* spec = n ? n->input(input) : nullptr;
  if (!spec || index < 0 || index >= int(spec->links.size()))
    return "node '" + node + "' has no link " + std::to_string(index) + " on input '" + input + "'";
  Graph next = graph_;
  auto& attrs = next.find(node)->inputRef(input).links[index].attrs;
  if (std::erase_if(attrs, [&](const ParamSpec& a) { return a.name == attr; }) == 0) return "";
  return commit(std::move(next), "");
}

std::string GraphEditor::moveLink(const std::string& node, const std::string& input, int from,
                                  int to) {
  const NodeSpec* n = graph_.find(node);
  const InputSpec* in = n ? n->input(input) : nullptr;
  const int count = in ? int(in->links.size()) : 0;
  if (from < 0 || from >= count || to < 0 || to >= count)
    return "node '" + node + "' input '" + input + "' has no links " + std::to_string(from) +
           " and " + std::to_string(to);
  Graph next = graph_;
  auto& links = next.find(node)->inputRef(input).links;
  Connection c = std::move(links[from]);
  links.erase(links.begin() + from);
  links.insert(links.begin() + to, std::move(c));
  return commit(std::move(next), "");
}

namespace {

bool allDigits(const std::string& s) {
  return !s.empty() && s.size() < 10 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit((unsigned char)c); });
}

}  // namespace

std::string GraphEditor::resolveLink(const std::string& node, const std::string& input,
                                     const std::string& selector, int& index) const {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  const InputDecl* in = d->input(input);
  if (!in) return d->type + " has no input '" + input + "'" + suggestion(input, names(d->inputs));
  if (!in->multi) {
    std::vector<std::string> lists;
    for (const auto& i : d->inputs)
      if (i.multi) lists.push_back(i.name);
    return "'" + input + "' is a single input; only the links of a list input have attributes" +
           (lists.empty() ? std::string(" (" + d->type + " has none)") : suggestion(input, lists));
  }
  const InputSpec* spec = graph_.find(node)->input(input);
  const std::vector<Connection> none;
  const auto& links = spec ? spec->links : none;
  // A bare `node` link means the source's first output: name it, so users see the port to write.
  auto source = [&](const Connection& c) {
    if (!c.from.port.empty()) return c.from.node + "." + c.from.port;
    const NodeSpec* src = graph_.find(c.from.node);
    const NodeDecl* sd = src ? reg_->find(src->type) : nullptr;
    return sd && !sd->outputs.empty() ? c.from.node + "." + sd->outputs[0].name : c.from.node;
  };
  auto listing = [&](const std::vector<int>& which) {
    std::string s;
    for (int i : which)
      s += (s.empty() ? "" : ", ") + std::to_string(i) + " (" + source(links[i]) + ")";
    return s.empty() ? std::string("none") : s;
  };
  std::vector<int> all(links.size());
  for (size_t i = 0; i < links.size(); ++i) all[i] = int(i);
  const std::string where = node + "." + input;
  if (allDigits(selector)) {
    index = std::stoi(selector);
    if (index >= int(links.size()))
      return where + " has no link " + selector + "; its links: " + listing(all);
    return "";
  }
  const auto ref = LinkRef::parse(selector);
  if (!ref) return "'" + selector + "' is neither a link index nor a source (node or node.port)";
  std::vector<int> hits;
  for (int i : all) {
    const std::string s = source(links[i]);
    if (links[i].from.node == ref->node && (ref->port.empty() || s == ref->node + "." + ref->port))
      hits.push_back(i);
  }
  if (hits.size() == 1) {
    index = hits[0];
    return "";
  }
  if (hits.empty())
    return "no link of " + where + " comes from '" + selector + "'; its links: " + listing(all);
  return "'" + selector + "' feeds " + std::to_string(hits.size()) + " links of " + where + ": " +
         listing(hits) + "; name one by index (" + where + "." + std::to_string(hits[0]) +
         ") or by port (" + where + "[" + source(links[hits[0]]) + "])";
}

std::string GraphEditor::resolveTarget(const std::string& target, Target& out) const {
  const std::string form =
      "write node.param, node.param[i], node.input.N.attr or node.input[source].attr";
  out = Target{};
  const size_t cut = target.find_first_of(".[");
  if (cut == std::string::npos || cut == 0 || target[cut] == '[')
    return "'" + target + "' names no parameter: " + form;
  out.node = target.substr(0, cut);
  const std::string rest = target.substr(cut + 1);
  const size_t cut2 = rest.find_first_of(".[");
  if (cut2 == std::string::npos) {
    std::string err;
    const NodeDecl* d = declOf(out.node, err);
    if (!d) return err;
    if (!d->param(rest))
      if (const InputDecl* in = d->input(rest)) {
        if (!in->multi) return "'" + rest + "' is an input (a link), not a parameter";
        std::string attrs;
        for (const auto& p : in->linkParams) attrs += (attrs.empty() ? "" : ", ") + p.name;
        return "'" + rest +
               "' is a list of links, not a parameter: set one link's attribute, e.g. " + out.node +
               "." + rest + ".0." + (in->linkParams.empty() ? "attr" : in->linkParams[0].name) +
               " (attributes: " + attrs + ")";
      }
    out.param = rest;
    return "";
  }
  const std::string input = rest.substr(0, cut2);
  // node.param[i]: an element of a list parameter.
  if (rest[cut2] == '[' && rest.back() == ']' && rest.find(']') == rest.size() - 1) {
    std::string err;
    const NodeDecl* d = declOf(out.node, err);
    if (!d) return err;
    if (d->param(input)) {
      const std::string i = rest.substr(cut2 + 1, rest.size() - cut2 - 2);
      if (!allDigits(i))
        return "'" + target + "': an element of '" + input + "' is named by its index, " +
               out.node + "." + input + "[0] for the first";
      out.param = input;
      out.element = std::stoi(i);
      return "";
    }
  }
  std::string selector;
  if (rest[cut2] == '.') {
    const std::string tail = rest.substr(cut2 + 1);
    const size_t dot = tail.find('.');
    if (dot == std::string::npos) return "'" + target + "': " + form;
    selector = tail.substr(0, dot);
    out.attr = tail.substr(dot + 1);
    if (!allDigits(selector))
      return "'" + target + "': '" + selector +
             "' is not a link index; to pick a link by its source write " + out.node + "." + input +
             "[" + selector + "...].attr";
  } else {
    const size_t close = rest.find(']', cut2);
    if (close == std::string::npos) return "'" + target + "': missing ']'";
    selector = rest.substr(cut2 + 1, close - cut2 - 1);
    if (close + 1 >= rest.size() || rest[close + 1] != '.') return "'" + target + "': " + form;
    out.attr = rest.substr(close + 2);
  }
  if (out.attr.empty() || out.attr.find_first_of(".[]") != std::string::npos)
    return "'" + target + "': " + form;
  out.input = input;
  return resolveLink(out.node, input, selector, out.link);
}

std::string GraphEditor::setByName(const std::string& target, const std::string& text) {
  Target t;
  if (auto e = resolveTarget(target, t); !e.empty()) return e;
  if (!t.input.empty()) return setLinkAttr(t.node, t.input, t.link, t.attr, text);
  if (t.element >= 0) return setListElement(t.node, t.param, t.element, text);
  return setParam(t.node, t.param, text);
}

std::string GraphEditor::moveNode(const std::string& id, std::array<double, 2> xy) {
  if (!graph_.find(id)) return "no node '" + id + "'" + suggestion(id, ids(graph_));
  Graph next = graph_;
  auto it =
      std::find_if(next.editor.begin(), next.editor.end(), [&](auto& p) { return p.node == id; });
  if (it == next.editor.end())
    next.editor.push_back({id, xy});
  else
    it->xy = xy;
  return commit(std::move(next), "move:" + id);
}

}  // namespace strata

namespace strata {

std::string GraphEditor::freshId(const std::string& type) const {
  std::string base;
  for (char c : type) base += char(std::tolower(static_cast<unsigned char>(c)));
  if (!graph_.find(base)) return base;
  for (int i = 2;; ++i)
    if (!graph_.find(base + std::to_string(i))) return base + std::to_string(i);
}

void GraphEditor::beginGroup() {
  groupKey_ = "group:" + std::to_string(++groups_);
}

void GraphEditor::endGroup() {
  groupKey_.clear();
}

std::string GraphEditor::replaceGraph(Graph g) {
  return commit(std::move(g), "");
}

}  // namespace strata
