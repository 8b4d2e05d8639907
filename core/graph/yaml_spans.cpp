#include "graph/yaml_spans.h"

#if STRATA_HAVE_LIBYAML
#include <yaml.h>
#endif

#include <memory>

namespace strata {

const YamlSpan* YamlSpan::get(const std::string& k) const {
  const int i = indexOf(k);
  return i < 0 ? nullptr : &val(size_t(i));
}

int YamlSpan::indexOf(const std::string& k) const {
  if (kind != Kind::Mapping) return -1;
  for (size_t i = 0; i < pairs(); ++i)
    if (key(i).kind == Kind::Scalar && key(i).value == k) return int(i);
  return -1;
}

size_t YamlSpan::contentEnd() const {
  if (kind == Kind::Scalar || flow || items.empty()) return end;
  return items.back().contentEnd();
}

#if STRATA_HAVE_LIBYAML

namespace {

// libyaml's marks count characters; the text is edited by bytes.
class Offsets {
 public:
  explicit Offsets(const std::string& t) {
    for (size_t i = 0; i < t.size(); ++i)
      if ((static_cast<unsigned char>(t[i]) & 0xc0) != 0x80) byte_.push_back(i);
    byte_.push_back(t.size());
  }
  size_t operator()(size_t charIndex) const {
    return charIndex < byte_.size() ? byte_[charIndex] : byte_.back();
  }

 private:
  std::vector<size_t> byte_;
};

struct Parser {
  yaml_parser_t p;
  yaml_event_t e;
  bool have = false;
  Parser(const std::string& text) {
    yaml_parser_initialize(&p);
    yaml_parser_set_input_string(&p, reinterpret_cast<const unsigned char*>(text.data()),
                                 text.size());
  }
  ~Parser() {
    if (have) yaml_event_delete(&e);
    yaml_parser_delete(&p);
  }
  bool next() {
    if (have) yaml_event_delete(&e);
    have = yaml_parser_parse(&p, &e) != 0;
    return have;
  }
};

constexpr int kMaxDepth = 64;  // graphs nest four deep; anything deeper is not one

bool build(Parser& ps, const Offsets& at, YamlSpan& out, int depth, std::string& why) {
  const yaml_event_t& e = ps.e;
  out.begin = at(e.start_mark.index);
  out.line = e.start_mark.line;
  out.column = e.start_mark.column;
  switch (e.type) {
    case YAML_ALIAS_EVENT:
      why = "the file uses a YAML alias";
      return false;
    case YAML_SCALAR_EVENT:
      if (e.data.scalar.anchor ||
          (e.data.scalar.tag && !e.data.scalar.plain_implicit && !e.data.scalar.quoted_implicit)) {
        why = "the file uses a YAML anchor or tag";
        return false;
      }
      out.kind = YamlSpan::Kind::Scalar;
      out.plain = e.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
      out.value.assign(reinterpret_cast<const char*>(e.data.scalar.value), e.data.scalar.length);
      out.end = at(e.end_mark.index);
      return true;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
      const bool seq = e.type == YAML_SEQUENCE_START_EVENT;
      if ((seq ? e.data.sequence_start.anchor : e.data.mapping_start.anchor) ||
          (seq ? !e.data.sequence_start.implicit : !e.data.mapping_start.implicit)) {
        why = "the file uses a YAML anchor or tag";
        return false;
      }
      if (depth >= kMaxDepth) {
        why = "the file nests deeper than a graph does";
        return false;
      }
      out.kind = seq ? YamlSpan::Kind::Sequence : YamlSpan::Kind::Mapping;
      out.flow = seq ? e.data.sequence_start.style == YAML_FLOW_SEQUENCE_STYLE
                     : e.data.mapping_start.style == YAML_FLOW_MAPPING_STYLE;
      const yaml_event_type_t endType = seq ? YAML_SEQUENCE_END_EVENT : YAML_MAPPING_END_EVENT;
      for (;;) {
        if (!ps.next()) {
          why = "libyaml cannot read the file";
          return false;
        }
        if (ps.e.type == endType) {
          out.end = at(ps.e.end_mark.index);
          return true;
        }
        out.items.emplace_back();
        if (!build(ps, at, out.items.back(), depth + 1, why)) return false;
      }
    }
    default:
      why = "unexpected YAML event";
      return false;
  }
}

}  // namespace

std::optional<YamlSpan> scanYaml(const std::string& text, std::string* whyOut) {
  std::string why;
  auto failed = [&] {
    if (whyOut) *whyOut = why;
    return std::nullopt;
  };
  const Offsets at(text);
  Parser ps(text);
  // STREAM-START, DOCUMENT-START, the root, DOCUMENT-END, STREAM-END.
  if (!ps.next() || ps.e.type != YAML_STREAM_START_EVENT || !ps.next() ||
      ps.e.type != YAML_DOCUMENT_START_EVENT || !ps.next()) {
    why = "libyaml cannot read the file";
    return failed();
  }
  YamlSpan root;
  if (!build(ps, at, root, 0, why)) return failed();
  if (!ps.next() || ps.e.type != YAML_DOCUMENT_END_EVENT || !ps.next() ||
      ps.e.type != YAML_STREAM_END_EVENT) {
    why = "the file holds more than one YAML document";
    return failed();
  }
  return root;
}

#else

// Built without libyaml (the lean build): the text cannot be edited in place, so the saver
// writes its own layout and says why.
std::optional<YamlSpan> scanYaml(const std::string&, std::string* whyOut) {
  if (whyOut) *whyOut = "strata was built without libyaml, which saving in place needs";
  return std::nullopt;
}

#endif

}  // namespace strata
