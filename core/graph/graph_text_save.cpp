#include "graph/graph_text_save.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "graph/graph_yaml.h"
#include "graph/graph_yaml_values.h"
#include "graph/yaml_spans.h"

namespace strata {

namespace {

using Kind = YamlSpan::Kind;

struct Unsupported {
  std::string why;
};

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

class Editor {
 public:
  Editor(const std::string& src, const Registry& reg) : src_(src), reg_(reg) {
    nl_ = src.find("\r\n") != std::string::npos ? "\r\n" : "\n";
  }

  // The nodes whose positions the saved file holds (what the read-back must find).
  std::vector<std::string> writtenPositions;

  std::string apply() {
    std::sort(edits_.begin(), edits_.end(), [](const Edit& a, const Edit& b) {
      return a.begin != b.begin ? a.begin > b.begin : a.order > b.order;
    });
    for (size_t i = 1; i < edits_.size(); ++i)
      if (edits_[i].end > edits_[i - 1].begin) throw Unsupported{"two edits overlap"};
    std::string out = src_;
    for (const auto& e : edits_) out.replace(e.begin, e.end - e.begin, e.text);
    return out;
  }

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
  }

 private:
  struct Edit {
    size_t begin, end;
    std::string text;
    int order;  // insertions at one place keep the order they were made in
  };

  void edit(size_t b, size_t e, std::string t) {
    edits_.push_back({b, e, std::move(t), int(edits_.size())});
  }
  void replace(const YamlSpan& s, std::string t) { edit(s.begin, s.end, std::move(t)); }

  size_t lineStart(size_t pos) const {
    const size_t nl = src_.rfind('\n', pos == 0 ? 0 : pos - 1);
    return pos == 0 || nl == std::string::npos ? 0 : nl + 1;
  }
  // The end of the line holding the character before `pos` (its '\r\n' or '\n', or the end).
  size_t lineEnd(size_t pos) const {
    size_t e = src_.find('\n', pos == 0 ? 0 : pos - 1);
    if (e == std::string::npos) return src_.size();
    if (e > 0 && src_[e - 1] == '\r') --e;
    return e;
  }
  size_t afterLine(size_t pos) const {  // past the line break of that line
    const size_t e = src_.find('\n', pos == 0 ? 0 : pos - 1);
    return e == std::string::npos ? src_.size() : e + 1;
  }
  bool firstOnLine(const YamlSpan& s) const {
    const size_t ls = lineStart(s.begin);
    return src_.find_first_not_of(' ', ls) == s.begin;
  }
  std::string original(const YamlSpan& s) const {
    return src_.substr(s.begin, s.contentEnd() - s.begin);
  }

  // --- one mapping's keys ---
  void setValue(const YamlSpan& v, const std::string& text) {
    if (v.kind == Kind::Scalar && v.begin == v.end) throw Unsupported{"an empty value"};
    if (v.kind == Kind::Sequence && !v.flow) {
      // A block list stays a block list: one "- item" line per entry, at its indentation.
      YAML::Node n = YAML::Load(text);
      std::string t;
      for (size_t i = 0; i < n.size(); ++i) {
        YAML::Emitter e;
        e << YAML::Flow << n[i];
        t += (i ? nl_ + std::string(v.column, ' ') : "") + "- " + e.c_str();
      }
      if (t.empty()) t = "[]";
      edit(v.begin, v.contentEnd(), t);
      return;
    }
    if (v.kind != Kind::Scalar && !v.flow) throw Unsupported{"a block map where a value was"};
    edit(v.begin, v.contentEnd(), text);
  }

  // `rest` follows the key's colon (" value", or a line break and an indented block).
  void addKey(const YamlSpan& map, const std::string& key, const std::string& rest) {
    if (map.flow) {
      if (map.items.empty()) {
        edit(map.begin + 1, map.begin + 1, key + ":" + rest);
        return;
      }
      edit(map.items.back().contentEnd(), map.items.back().contentEnd(), ", " + key + ":" + rest);
      return;
    }
    if (map.items.empty()) throw Unsupported{"an empty block map"};
    const size_t at = lineEnd(map.items.back().contentEnd());
    edit(at, at, nl_ + std::string(map.key(0).column, ' ') + key + ":" + rest);
  }

  void removeKey(const YamlSpan& map, size_t i) {
    const YamlSpan &k = map.key(i), &v = map.val(i);
    if (map.flow) {
      if (i > 0)
        edit(map.val(i - 1).contentEnd(), v.contentEnd(), "");
      else if (map.pairs() > 1)
        edit(k.begin, map.key(1).begin, "");
      else
        edit(k.begin, v.contentEnd(), "");
      return;
    }
    if (map.pairs() == 1) throw Unsupported{"removing the only key of a block map"};
    if (!firstOnLine(k)) throw Unsupported{"a key that shares its line"};
    edit(lineStart(k.begin), afterLine(v.contentEnd()), "");
  }

  // Makes `map` say `want` where it said `had`, key by key.
  void keys(const YamlSpan& map, const std::vector<std::pair<std::string, std::string>>& had,
            const std::vector<std::pair<std::string, std::string>>& want) {
    auto find = [](const auto& list, const std::string& k) -> const std::string* {
      for (const auto& [name, text] : list)
        if (name == k) return &text;
      return nullptr;
    };
    for (const auto& [k, text] : had)
      if (!find(want, k)) {
        const int i = map.indexOf(k);
        if (i < 0) throw Unsupported{"a key the file does not spell as the loader read it"};
        removeKey(map, size_t(i));
      }
    for (const auto& [k, text] : want) {
      const std::string* old = find(had, k);
      if (old && *old == text) continue;
      const int i = map.indexOf(k);
      if (old) {
        if (i < 0) throw Unsupported{"a key the file does not spell as the loader read it"};
        setValue(map.val(size_t(i)), text);
      } else {
        if (i >= 0) throw Unsupported{"a key the graph did not load"};
        addKey(map, k, " " + text);
      }
    }
  }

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

  static std::string join(const std::vector<std::string>& v, const std::string& sep) {
    std::string t;
    for (size_t i = 0; i < v.size(); ++i) t += (i ? sep : "") + v[i];
    return t;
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

  const std::string& src_;
  const Registry& reg_;
  std::string nl_;
  std::vector<Edit> edits_;
};

// The same graph, as the saver writes it (positions in any order).
bool sameGraph(Graph a, Graph b, const Registry& reg) {
  auto byNode = [](const EditorPosition& x, const EditorPosition& y) { return x.node < y.node; };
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
