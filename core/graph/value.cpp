#include "graph/value.h"

#include <cmath>
#include <sstream>

namespace strata {

const char* toString(ParamType t) {
  switch (t) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "integer";
    case ParamType::Float:
      return "number";
    case ParamType::String:
      return "string";
    case ParamType::Path:
      return "path";
    case ParamType::Enum:
      return "choice";
    case ParamType::Vec3:
      return "3-vector";
    case ParamType::Color:
      return "colour (number or [r, g, b])";
    case ParamType::FloatList:
      return "list of numbers";
    case ParamType::TupleList:
      return "list of tuples";
  }
  return "?";
}

static void formatNumber(std::ostringstream& s, double d) {
  if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 1e15) {
    s << static_cast<long long>(d);
  } else {
    s << d;
  }
}

std::string formatValue(const Value& v) {
  std::ostringstream s;
  s.precision(9);
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          s << "(none)";
        } else if constexpr (std::is_same_v<T, bool>) {
          s << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, int64_t>) {
          s << x;
        } else if constexpr (std::is_same_v<T, double>) {
          formatNumber(s, x);
        } else if constexpr (std::is_same_v<T, std::string>) {
          s << x;
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          s << '[';
          for (size_t i = 0; i < x.size(); ++i) {
            if (i) s << ", ";
            formatNumber(s, x[i]);
          }
          s << ']';
        } else {
          s << '[';
          for (size_t i = 0; i < x.size(); ++i) {
            s << (i ? ", [" : "[");
            for (size_t j = 0; j < x[i].size(); ++j) {
              if (j) s << ", ";
              formatNumber(s, x[i][j]);
            }
            s << ']';
          }
          s << ']';
        }
      },
      v);
  return s.str();
}

bool valuesEqual(const Value& a, const Value& b) {
  return a == b;
}

}  // namespace strata
