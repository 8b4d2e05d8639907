#include "graph/param_view.h"

namespace strata {

const Value& ParamView::get(const std::string& name) const {
  for (const auto& v : *values_)
    if (v.name == name) return v.value;
  for (const auto& d : *decls_)
    if (d.name == name) return d.def;
  throw Error("internal: parameter '" + name + "' is not declared");
}

bool ParamView::isSet(const std::string& name) const {
  return !std::holds_alternative<std::monostate>(get(name));
}

double ParamView::number(const std::string& name) const {
  const Value& v = get(name);
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  if (auto l = std::get_if<std::vector<double>>(&v); l && !l->empty()) return (*l)[0];
  throw Error("internal: parameter '" + name + "' is not a number");
}

int64_t ParamView::integer(const std::string& name) const {
  const Value& v = get(name);
  if (auto i = std::get_if<int64_t>(&v)) return *i;
  if (auto d = std::get_if<double>(&v)) return static_cast<int64_t>(*d);
  throw Error("internal: parameter '" + name + "' is not an integer");
}

bool ParamView::flag(const std::string& name) const {
  if (auto b = std::get_if<bool>(&get(name))) return *b;
  throw Error("internal: parameter '" + name + "' is not a bool");
}

const std::string& ParamView::text(const std::string& name) const {
  if (auto s = std::get_if<std::string>(&get(name))) return *s;
  static const std::string empty;
  return empty;
}

glm::vec3 ParamView::vec3(const std::string& name) const {
  const Value& v = get(name);
  if (auto l = std::get_if<std::vector<double>>(&v); l && l->size() == 3)
    return {float((*l)[0]), float((*l)[1]), float((*l)[2])};
  const float s = static_cast<float>(number(name));
  return {s, s, s};
}

std::vector<double> ParamView::list(const std::string& name) const {
  const Value& v = get(name);
  if (auto l = std::get_if<std::vector<double>>(&v)) return *l;
  if (std::holds_alternative<std::monostate>(v)) return {};
  return {number(name)};
}

std::vector<Tuple> ParamView::tuples(const std::string& name) const {
  if (auto t = std::get_if<std::vector<Tuple>>(&get(name))) return *t;
  return {};
}

}  // namespace strata
