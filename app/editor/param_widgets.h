#pragma once
// One widget per declared parameter type, for node parameters and per-link attributes alike:
// sliders within the declared (or slider) range, colour pickers, enums, paths with a picker,
// text for lists. The widget reports an edit as YAML text, so it goes through GraphEditor's
// checks like every other change.
#include <string>

#include "graph/node_decl.h"
#include "graph/value.h"

namespace strata::editor {

struct ParamEdit {
  enum Kind { None, Set, Reset, Browse } kind = None;
  std::string yaml;       // the new value (Set)
  bool released = false;  // the widget was let go: the edit's undo step is complete
};

// `current` is the written value or the default; `isWritten` shows a reset button.
// `mark` names the widget for scripts ("comp.layers.1.gain").
ParamEdit paramWidget(const ParamDecl& d, const Value& current, bool isWritten,
                      const std::string& mark);

std::string toYaml(const Value& v);
std::string yamlNumber(double x);

}  // namespace strata::editor
