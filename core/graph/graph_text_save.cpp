#include "graph/graph_text_save.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "graph/graph_yaml.h"
#include "graph/graph_yaml_values.h"
#include "graph/yaml_spans.h"
#include "graph/yaml_text_edit.h"

namespace strata {

namespace {

// The saver's text for what a node writes under each key (params, single inputs); list inputs
// are kept apart, entry by entry.
struct NodeText {
  std::vector<std::pair<std::string, std::string>> keys;  // in the graph's order
  std::map<std::string, const InputSpec*> lists;
};

NodeText nodeText(const NodeSpec& n, const Registry& reg) {
  NodeText t;
  const NodeDecl* decl = reg.find(n.type);
  for (const auto& p : n.params) t.keys.push_back({p.name, valueText(p.value)});
  for (const auto& in : n.inputs) {
    const InputDecl* d = decl ? decl->input(in.name) : nullptr;
    if (d && d->multi)
      t.lists[in.name] = &in;
    else
      t.keys.push_back({in.name, in.links.empty() ? "null" : in.links.front().from.text()});
  }
  return t;
}

std::string positionText(const EditorPosition& p) {
  return valueText(
      std::vector<double>{std::round(p.xy[0] * 10) / 10, std::round(p.xy[1] * 10) / 10});
}

// Every collection in `n` written in flow style ([..], {..}): YAML's style is not its content.
void allFlow(YAML::Node n) {
  n.SetStyle(YAML::EmitterStyle::Flow);
  if (n.IsSequence())
    for (auto item : n) allFlow(item);
  else if (n.IsMap())
    for (auto kv : n) allFlow(kv.second);
}

class Editor : public YamlTextEditor {
 public:
  Editor(const std::string& src, const Registry& reg) : YamlTextEditor(src), reg_(reg) {}

  // The nodes whose positions the saved file holds (what the read-back must find).
  std::vector<std::string> writtenPositions;

  void graph(const YamlSpan& root, const Graph& before, const Graph& now) {
    if (root.kind != Kind::Mapping || root.flow) throw Unsupported{"the file is not a block map"};
    if (before.name != now.name) {
      const YamlSpan* n = root.get("name");
      if (!n || n->kind != Kind::Scalar) throw Unsupported{"the graph was renamed"};
      replace(*n, valueText(now.name));
    }
    const YamlSpan* nodes = root.get("nodes");
    if (!nodes || nodes->kind != Kind::Mapping) throw Unsupported{"'nodes' is not a map"};
    nodeList(*nodes, before, now);
    positions(root, before, now);
    animation(root, before, now);
  }

 private:
  // --- a list input (Composite layers) ---
  void list(const YamlSpan& node, const std::string& name, const InputSpec* had,
            const InputSpec* want) {
    const YamlSpan* s = node.get(name);
    std::vector<std::string> items;
    if (want)
      for (const auto& c : want->links) items.push_back(linkItemText(c));
    if (!s) {
      if (!had && !want) return;
      if (had) throw Unsupported{"a list the file does not spell as the loader read it"};
      addKey(node, name, " [" + join(items, ", ") + "]");
      return;
    }
    if (s->kind != Kind::Sequence) throw Unsupported{"a list input that is not a list"};
    if (!want) {
      removeKey(node, size_t(node.indexOf(name)));
      return;
    }
    const size_t n = had ? had->links.size() : 0;
    if (n != s->items.size())
      throw Unsupported{"a list the file does not spell as the loader read it"};
    bool sameLinks = n == want->links.size();
    for (size_t i = 0; sameLinks && i < n; ++i)
      sameLinks = had->links[i].from.text() == want->links[i].from.text();
    if (sameLinks) {
      // Entry by entry: a gain drag changes the gain and nothing else.
      for (size_t i = 0; i < n; ++i) {
        const Connection &a = had->links[i], &b = want->links[i];
        if (linkItemText(a) == linkItemText(b)) continue;
        const YamlSpan& item = s->items[i];
        if (item.kind != Kind::Mapping) {
          replace(item, linkItemText(b));
          continue;
        }
        std::vector<std::pair<std::string, std::string>> ka, kb;
        for (const auto& p : a.attrs) ka.push_back({p.name, valueText(p.value)});
        for (const auto& p : b.attrs) kb.push_back({p.name, valueText(p.value)});
        keys(item, ka, kb);
      }
      return;
    }
    // Entries added, removed or moved: the list is written again in its own style, entries
    // that did not change in their own text.
    std::vector<bool> used(n, false);
    for (size_t j = 0; j < want->links.size(); ++j)
      for (size_t i = 0; i < n; ++i)
        if (!used[i] && linkItemText(had->links[i]) == items[j]) {
          used[i] = true;
          items[j] = original(s->items[i]);
          break;
        }
    if (s->flow) {
      edit(s->begin, s->end, "[" + join(items, ", ") + "]");
    } else if (items.empty()) {
      edit(s->begin, s->contentEnd(), "[]");
    } else {
      std::string t;
      for (size_t j = 0; j < items.size(); ++j)
        t += (j ? nl_ + std::string(s->column, ' ') : "") + "- " + items[j];
      edit(s->begin, s->contentEnd(), t);
    }
  }

  void node(const YamlSpan& body, const NodeSpec& a, const NodeSpec& b) {
    if (body.kind != Kind::Mapping) throw Unsupported{"a node that is not a map"};
    if (a.type != b.type) throw Unsupported{"a node changed its type"};
    const NodeText ta = nodeText(a, reg_), tb = nodeText(b, reg_);
    keys(body, ta.keys, tb.keys);
    std::map<std::string, std::pair<const InputSpec*, const InputSpec*>> lists;
    for (const auto& [k, in] : ta.lists) lists[k].first = in;
    for (const auto& [k, in] : tb.lists) lists[k].second = in;
    for (const auto& [k, ab] : lists) list(body, k, ab.first, ab.second);
  }

  // A new node, in the style most of the file's nodes are written in.
  std::string newNode(const YamlSpan& nodes, const NodeSpec& n) {
    size_t flow = 0, block = 0, bodyIndent = 0, valueColumn = 0;
    bool aligned = true;
    for (size_t i = 0; i < nodes.pairs(); ++i) {
      const YamlSpan& v = nodes.val(i);
      if (v.kind != Kind::Mapping) continue;
      if (v.flow) {
        ++flow;
        if (v.line == nodes.key(i).line) {
          if (valueColumn && valueColumn != v.column) aligned = false;
          valueColumn = v.column;
        }
      } else {
        ++block;
        if (!v.items.empty()) bodyIndent = v.key(0).column;
      }
    }
    const NodeText t = nodeText(n, reg_);
    std::vector<std::pair<std::string, std::string>> all{{"type", n.type}};
    all.insert(all.end(), t.keys.begin(), t.keys.end());
    for (const auto& [k, in] : t.lists) {
      std::vector<std::string> items;
      for (const auto& c : in->links) items.push_back(linkItemText(c));
      all.push_back({k, "[" + join(items, ", ") + "]"});
    }
    if (nodes.flow || flow >= block) {
      std::vector<std::string> pairs;
      for (const auto& [k, v] : all) pairs.push_back(k + ": " + v);
      const size_t keyColumn = nodes.pairs() ? nodes.key(0).column : 2;
      const size_t minColumn = keyColumn + n.id.size() + 2;
      const size_t pad =
          aligned && valueColumn > minColumn && !nodes.flow ? valueColumn - minColumn : 0;
      return std::string(pad + 1, ' ') + "{" + join(pairs, ", ") + "}";
    }
    if (!bodyIndent) bodyIndent = (nodes.pairs() ? nodes.key(0).column : 2) + 2;
    std::string r;
    for (const auto& [k, v] : all) r += nl_ + std::string(bodyIndent, ' ') + k + ": " + v;
    return r;
  }

  void nodeList(const YamlSpan& nodes, const Graph& before, const Graph& now) {
    if (nodes.pairs() != before.nodes.size())
      throw Unsupported{"the file's nodes are not the graph's"};
    // Renames keep their place: a node gone and one new at the same index, of one type.
    std::map<std::string, std::string> renamed;  // new id → old id
    for (size_t i = 0; i < now.nodes.size() && i < before.nodes.size(); ++i) {
      const NodeSpec &b = before.nodes[i], &a = now.nodes[i];
      if (a.id != b.id && !before.find(a.id) && !now.find(b.id) && a.type == b.type)
        renamed[a.id] = b.id;
    }
    std::vector<std::string> kept;  // old ids that stay, in the new order
    for (const auto& n : now.nodes) {
      const auto r = renamed.find(n.id);
      if (r != renamed.end())
        kept.push_back(r->second);
      else if (before.find(n.id))
        kept.push_back(n.id);
    }
    std::vector<std::string> oldOrder;
    for (const auto& n : before.nodes)
      if (std::find(kept.begin(), kept.end(), n.id) != kept.end()) oldOrder.push_back(n.id);
    if (oldOrder != kept) throw Unsupported{"nodes were reordered"};
    for (size_t i = 0; i < before.nodes.size(); ++i) {
      const NodeSpec& b = before.nodes[i];
      if (nodes.key(i).value != b.id) throw Unsupported{"the file's nodes are not the graph's"};
      if (std::find(kept.begin(), kept.end(), b.id) == kept.end()) removeKey(nodes, i);
    }
    for (const auto& n : now.nodes) {
      const auto r = renamed.find(n.id);
      const std::string old = r != renamed.end() ? r->second : n.id;
      const int i = before.find(old) ? nodes.indexOf(old) : -1;
      if (i < 0) {
        addKey(nodes, n.id, newNode(nodes, n));
        continue;
      }
      if (old != n.id) replace(nodes.key(size_t(i)), n.id);
      node(nodes.val(size_t(i)), *before.find(old), n);
    }
  }

  // The shot: its frames and fps, and its tracks one by one; a track the edits left alone keeps
  // its text, a changed one is written anew in its own style (block lists stay block lists).
  void animation(const YamlSpan& root, const Graph& before, const Graph& now) {
    const std::string had = before.animation ? before.animation->yaml : "";
    const std::string want = now.animation ? now.animation->yaml : "";
    if (had == want) return;
    const YamlSpan* a = root.get("animation");
    if (!now.animation) {
      if (a) removeKey(root, size_t(root.indexOf("animation")));
      return;
    }
    const YAML::Node h = YAML::Load(had), w = YAML::Load(want);
    if (!a) {
      std::string t;
      for (const auto& [k, text] : entries(w)) t += nl_ + "  " + k + ": " + text;
      addKey(root, "animation", t);
      return;
    }
    if (a->kind != Kind::Mapping || a->flow) throw Unsupported{"a flow 'animation' map"};
    auto withoutTracks = [&](const YAML::Node& n) {
      auto e = entries(n);
      std::erase_if(e, [](const auto& kv) { return kv.first == "tracks"; });
      return e;
    };
    // The tracks first: a track added at the end of the last key's block lands before a key
    // added after that block (insertions at one place keep their order).
    const YamlSpan* t = a->get("tracks");
    if (t && t->kind == Kind::Mapping && !t->flow && h["tracks"] && w["tracks"] &&
        w["tracks"].size() > 0)
      keys(*t, entries(h["tracks"]), entries(w["tracks"]));
    else
      keys(*a, entries(h, "tracks"), entries(w, "tracks"));
    keys(*a, withoutTracks(h), withoutTracks(w));
  }
  // A map's keys (or only `only`) and their values as flow text.
  static std::vector<std::pair<std::string, std::string>> entries(const YAML::Node& map,
                                                                  const std::string& only = "") {
    std::vector<std::pair<std::string, std::string>> out;
    if (map.IsMap())
      for (const auto& kv : map)
        if (only.empty() || kv.first.Scalar() == only) {
          YAML::Node v = YAML::Clone(kv.second);
          allFlow(v);
          out.emplace_back(kv.first.Scalar(), YAML::Dump(v));
        }
    return out;
  }

  void positions(const YamlSpan& root, const Graph& before, const Graph& now) {
    std::map<std::string, std::string> had, want;
    for (const auto& p : before.editor) had[p.node] = positionText(p);
    for (const auto& p : now.editor) want[p.node] = positionText(p);
    const YamlSpan* ed = root.get("editor");
    const YamlSpan* pos = ed && ed->kind == Kind::Mapping ? ed->get("positions") : nullptr;
    if (pos && pos->kind == Kind::Mapping)
      for (size_t i = 0; i < pos->pairs(); ++i)
        if (want.count(pos->key(i).value)) writtenPositions.push_back(pos->key(i).value);
    if (had == want) return;
    if (!ed) {
      // No editor block yet: one at the end, with every position, so the layout comes back.
      if (now.editor.empty()) return;
      const size_t unit = std::max<size_t>(
          2, root.get("nodes")->items.empty() ? 2 : root.get("nodes")->key(0).column);
      std::string t = src_.empty() || src_.back() == '\n' ? "" : nl_;
      t += "editor:" + nl_ + std::string(unit, ' ') + "positions:" + nl_;
      for (const auto& p : now.editor) {
        t += std::string(2 * unit, ' ') + p.node + ": " + positionText(p) + nl_;
        writtenPositions.push_back(p.node);
      }
      edit(src_.size(), src_.size(), t);
      return;
    }
    if (!pos || pos->kind != Kind::Mapping) throw Unsupported{"an editor block without positions"};
    for (const auto& [id, text] : had)
      if (!want.count(id))
        if (const int i = pos->indexOf(id); i >= 0) removeKey(*pos, size_t(i));
    for (const auto& p : now.editor) {
      const std::string& text = want[p.node];
      const auto h = had.find(p.node);
      if (h != had.end() && h->second == text) continue;
      if (const int i = pos->indexOf(p.node); i >= 0) {
        setValue(pos->val(size_t(i)), text);
      } else {
        addKey(*pos, p.node, " " + text);
        writtenPositions.push_back(p.node);
      }
    }
  }

  const Registry& reg_;
};

// The same graph, as the saver writes it (positions in any order).
bool sameGraph(Graph a, Graph b, const Registry& reg) {
  auto byNode = [](const EditorPosition& x, const EditorPosition& y) { return x.node < y.node; };
  // A shot is the same whatever style (flow or block) its YAML is written in.
  for (Graph* g : {&a, &b})
    if (g->animation) {
      YAML::Node n = YAML::Load(g->animation->yaml);
      allFlow(n);
      g->animation->yaml = YAML::Dump(n);
    }
  std::sort(a.editor.begin(), a.editor.end(), byNode);
  std::sort(b.editor.begin(), b.editor.end(), byNode);
  return saveGraph(a, reg) == saveGraph(b, reg);
}

}  // namespace

TextSave saveGraphText(const Graph& now, const Registry& reg, const std::string& original,
                       const Graph* baseline) {
  auto rewrite = [&](const std::string& why) { return TextSave{saveGraph(now, reg), false, why}; };
  if (original.empty()) return rewrite("a new file");
  Diagnostics d;
  const Graph parsed = parseGraph(original, now.file, reg, d);
  if (!d.ok()) return rewrite("the file as loaded had errors");
  std::string why;
  const auto root = scanYaml(original, &why);
  if (!root) return rewrite(why);
  std::string text;
  Graph expected = now;
  try {
    Editor e(original, reg);
    // The file's own nodes and keys are where the edits land, so the file's graph decides
    // where; the baseline decides what counts as changed (the editor's own layout of nodes the
    // file gave no position is not an edit).
    Graph before = parsed;
    if (baseline) before.editor = baseline->editor;
    e.graph(*root, before, now);
    text = e.apply();
    std::erase_if(expected.editor, [&](const EditorPosition& p) {
      return std::find(e.writtenPositions.begin(), e.writtenPositions.end(), p.node) ==
             e.writtenPositions.end();
    });
  } catch (const Unsupported& u) {
    return rewrite(u.why);
  }
  Diagnostics back;
  const Graph reread = parseGraph(text, now.file, reg, back);
  if (!back.ok() || !sameGraph(reread, expected, reg))
    return rewrite("the edited text did not read back as the graph");
  return {text, true, ""};
}

}  // namespace strata
