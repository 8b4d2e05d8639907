#pragma once
// Editing a YAML text in place: edits are byte ranges of the text and what replaces them,
// placed by the spans libyaml reports (graph/yaml_spans.h), applied all at once from the end.
// A map's keys are set, added and removed line by line in the map's own style, so comments and
// the formatting of everything untouched stay as written. What cannot be said in place throws
// Unsupported; the caller then writes the whole file in its own layout. The graph saver
// (graph_text_save.cpp) walks the graph over it.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "graph/yaml_spans.h"

namespace strata {

struct Unsupported {
  std::string why;
};

class YamlTextEditor {
 public:
  using Kind = YamlSpan::Kind;

  explicit YamlTextEditor(const std::string& src) : src_(src) {
    nl_ = src.find("\r\n") != std::string::npos ? "\r\n" : "\n";
  }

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
        const YamlSpan& v = map.val(size_t(i));
        if (v.kind == Kind::Mapping && !v.flow) {
          // A block map given a flow value (`{}` once its last key went): the value moves up
          // beside its key, the lines around it kept.
          const size_t colon = src_.find(':', map.key(size_t(i)).end);
          if (colon == std::string::npos || colon >= v.begin)
            throw Unsupported{"a key without its colon"};
          edit(colon + 1, v.contentEnd(), " " + text);
        } else {
          setValue(v, text);
        }
      } else {
        if (i >= 0) throw Unsupported{"a key the graph did not load"};
        addKey(map, k, " " + text);
      }
    }
  }

  static std::string join(const std::vector<std::string>& v, const std::string& sep) {
    std::string t;
    for (size_t i = 0; i < v.size(); ++i) t += (i ? sep : "") + v[i];
    return t;
  }

 protected:
  const std::string& src_;
  std::string nl_;
  std::vector<Edit> edits_;
};

}  // namespace strata
