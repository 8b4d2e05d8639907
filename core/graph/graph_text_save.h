#pragma once
// Saving by editing the user's own text: comments, key order, flow or block style and the
// formatting of everything untouched stay as written. Only what differs between the graph as
// loaded and the graph as it is now is rewritten: a changed value in place, an added key at the
// end of its node in the node's style, a removed key with its line, an added node after the
// last one in the file's style. The edited text is read back and must give the graph exactly;
// when in-place editing cannot say it (anchors, a reordered node list, a structure the loader
// would not accept) the saver's own layout (saveGraph) is written instead, and `why` says so.
#include <string>

#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

struct TextSave {
  std::string text;
  bool preserved = false;  // false: the whole file was rewritten in the saver's layout
  std::string why;         // when not preserved
};

// `original` is the file's text as loaded; `baseline` the graph the edits started from (the
// editor passes the graph as it opened it, positions it laid out included); by default the
// graph `original` parses to.
TextSave saveGraphText(const Graph& now, const Registry& reg, const std::string& original,
                       const Graph* baseline = nullptr);

}  // namespace strata
