// GraphEditor::setListElement: one element of a list parameter by name, for --set, jobs files
// and animation tracks (`layers.kd[1]`, `layers.color[0]`).
#include <algorithm>

#include "graph/graph_editor.h"
#include "graph/graph_yaml.h"
#include "graph/param_view.h"

namespace strata {

std::string GraphEditor::setListElement(const std::string& node, const std::string& param,
                                        int index, const std::string& text) {
  std::string err;
  const NodeDecl* d = declOf(node, err);
  if (!d) return err;
  const ParamDecl* p = d->param(param);
  const std::string name = node + "." + param;
  if (p->type != ParamType::FloatList && p->type != ParamType::TupleList)
    return "'" + name + "' is " + toString(p->type) + ", not a list: set it whole, " + name +
           "=...";
  const ParamView view(d->params, graph_.find(node)->params);
  // How many elements a one-value list stands for: as many as the node's longest list (a
  // Surfaces node's isovalues).
  size_t count = 0;
  for (const ParamDecl& q : d->params) {
    if (q.type == ParamType::FloatList) count = std::max(count, view.list(q.name).size());
    if (q.type == ParamType::TupleList) count = std::max(count, view.tuples(q.name).size());
  }
  // The element's own value, checked as a one-element list of this parameter.
  Value one;
  if (auto e = parseValueText("[" + text + "]", *p, one); !e.empty()) return e;
  // Spread a one-value list, check the index, set the element: the same for numbers and tuples.
  auto update = [&](auto list, const auto& element) -> std::string {
    if (list.size() == 1 && count > 1) list.assign(count, list[0]);
    if (list.empty() || index >= int(list.size()))
      return "'" + name + "' has " + std::to_string(list.size()) + " value(s): no element " +
             std::to_string(index) +
             (list.empty() ? " (give the whole list)"
                           : " (valid: 0 to " + std::to_string(list.size() - 1) + ")");
    list[index] = element;
    return setParam(node, param, formatValue(Value(std::move(list))));
  };
  if (p->type == ParamType::FloatList)
    return update(view.list(param), std::get<std::vector<double>>(one).front());
  return update(view.tuples(param), std::get<std::vector<Tuple>>(one).front());
}

}  // namespace strata
