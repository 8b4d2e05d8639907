#include "graph/graph_yaml_values.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace strata {

SourceLoc locOf(const YAML::Node& n, const std::string& file) {
  const auto m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

bool toDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool toInt(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

namespace {

std::string rangeText(const ParamDecl& d) {
  std::ostringstream s;
  s.precision(9);
  s << "[" << d.min << ", " << d.max << "]";
  return s.str();
}

std::string checkRange(double x, const ParamDecl& d) {
  if (x < d.min || x > d.max) {
    std::ostringstream s;
    s.precision(9);
    s << "parameter '" << d.name << "' = " << x << " is out of range " << rangeText(d);
    return s.str();
  }
  return "";
}

std::string expect(const ParamDecl& d, const YAML::Node& n) {
  std::string what = toString(d.type);
  if (d.type == ParamType::TupleList)
    what = "list of [" + std::to_string(d.tupleSize) + " numbers] tuples";
  const bool vowel = std::string("aeiou").find(what[0]) != std::string::npos;
  return "parameter '" + d.name + "' expects " + (vowel ? "an " : "a ") + what + ", got " +
         describe(n);
}

std::string parseNumbers(const YAML::Node& n, const ParamDecl& d, std::vector<double>& out) {
  for (const auto& item : n) {
    double x;
    if (!toDouble(item, x)) return expect(d, n);
    if (auto e = checkRange(x, d); !e.empty()) return e;
    out.push_back(x);
  }
  return "";
}

}  // namespace

std::string parseValue(const YAML::Node& n, const ParamDecl& d, Value& out) {
  switch (d.type) {
    case ParamType::Bool: {
      bool b;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) return expect(d, n);
      out = b;
      return "";
    }
    case ParamType::Int: {
      int64_t i;
      if (!toInt(n, i)) return expect(d, n);
      if (auto e = checkRange(static_cast<double>(i), d); !e.empty()) return e;
      out = i;
      return "";
    }
    case ParamType::Float: {
      double x;
      if (!toDouble(n, x)) return expect(d, n);
      if (auto e = checkRange(x, d); !e.empty()) return e;
      out = x;
      return "";
    }
    case ParamType::String:
    case ParamType::Path:
      if (!n.IsScalar()) return expect(d, n);
      out = n.Scalar();
      return "";
    case ParamType::Enum: {
      if (!n.IsScalar()) return expect(d, n);
      for (const auto& c : d.choices)
        if (c == n.Scalar()) {
          out = c;
          return "";
        }
      return "parameter '" + d.name + "' has no choice '" + n.Scalar() + "'" +
             suggestion(n.Scalar(), d.choices);
    }
    case ParamType::Vec3:
    case ParamType::Color:
    case ParamType::FloatList: {
      if (n.IsScalar() && d.type != ParamType::Vec3) {
        double x;
        if (!toDouble(n, x)) return expect(d, n);
        if (auto e = checkRange(x, d); !e.empty()) return e;
        out = x;
        return "";
      }
      if (!n.IsSequence()) return expect(d, n);
      std::vector<double> v;
      if (auto e = parseNumbers(n, d, v); !e.empty()) return e;
      // An empty list only where the declaration's default is one (a Cutaway's 'only': all).
      const auto* def = std::get_if<std::vector<double>>(&d.def);
      const bool emptyMeans = d.type == ParamType::FloatList && def && def->empty();
      if ((d.type != ParamType::FloatList && v.size() != 3) || (v.empty() && !emptyMeans))
        return expect(d, n);
      out = std::move(v);
      return "";
    }
    case ParamType::TupleList: {
      if (!n.IsSequence() || n.size() == 0) return expect(d, n);
      std::vector<Tuple> t;
      for (const auto& item : n) {
        if (!item.IsSequence() || static_cast<int>(item.size()) != d.tupleSize) return expect(d, n);
        Tuple x;
        if (auto e = parseNumbers(item, d, x); !e.empty()) return e;
        t.push_back(std::move(x));
      }
      out = std::move(t);
      return "";
    }
  }
  return "internal: unhandled parameter type";
}

}  // namespace strata
