#pragma once
// Parameter values as they appear in graph files. A value keeps the shape it was written in
// (a scalar gain stays a scalar), so saving a graph gives back what the user wrote.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace strata {

using Tuple = std::vector<double>;
using Value = std::variant<std::monostate, bool, int64_t, double, std::string, std::vector<double>,
                           std::vector<Tuple>>;

enum class ParamType {
  Bool,
  Int,
  Float,
  String,
  Path,       // a file path, resolved against the graph file's folder
  Enum,       // one of ParamDecl::choices
  Vec3,       // exactly three numbers
  Color,      // a scalar (grey) or three numbers (RGB)
  FloatList,  // one or more numbers
  TupleList,  // a list of fixed-size tuples, e.g. transfer-function points [[x, a], ...]
};

const char* toString(ParamType t);
std::string formatValue(const Value& v);  // human-readable, for messages and the CLI
bool valuesEqual(const Value& a, const Value& b);

}  // namespace strata
