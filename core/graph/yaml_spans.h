#pragma once
// Where each node of a YAML text starts and ends, byte for byte, with its style: what editing
// the user's text in place needs. yaml-cpp keeps neither comments nor end positions, so this
// reads the text a second time with libyaml, whose parser events carry start and end marks.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace strata {

struct YamlSpan {
  enum class Kind { Scalar, Sequence, Mapping };
  Kind kind = Kind::Scalar;
  bool flow = false;            // a flow collection ([..], {..})
  bool plain = true;            // a scalar written without quotes or block indicators
  size_t begin = 0, end = 0;    // byte offsets; a block collection's end is where the next token
                                // starts, so use contentEnd() for its last character
  size_t line = 0, column = 0;  // of begin, 0-based (column in characters)
  std::string value;            // Scalar
  std::vector<YamlSpan> items;  // Sequence: the items; Mapping: key, value, key, value, ...

  size_t pairs() const { return items.size() / 2; }
  const YamlSpan& key(size_t i) const { return items[2 * i]; }
  const YamlSpan& val(size_t i) const { return items[2 * i + 1]; }
  // The value of scalar key `k` in a mapping, or null.
  const YamlSpan* get(const std::string& k) const;
  int indexOf(const std::string& k) const;  // pair index, or -1
  // One past the last character that belongs to it (a block collection: its last item's).
  size_t contentEnd() const;
};

// The document's root, or nullopt when libyaml cannot read it or it uses what in-place editing
// does not handle (anchors, aliases, tags, several documents). `why` says which.
std::optional<YamlSpan> scanYaml(const std::string& text, std::string* why = nullptr);

}  // namespace strata
