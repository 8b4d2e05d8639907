#pragma once
// Small text helpers the NRRD and MetaImage header checks share. Internal to core/io.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace strata::io::text {

inline std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

inline std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::istringstream in(s);
  std::string x;
  while (in >> x) w.push_back(x);
  return w;
}

inline bool toInt(const std::string& s, int64_t& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

// Finite or not: NRRD writes "nan" for an unknown spacing.
inline bool toDouble(const std::string& s, double& out) {
  if (s == "nan" || s == "NaN" || s == "NAN") {
    out = std::nan("");
    return true;
  }
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

inline std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline std::string num(double x) {
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

// The header's folder joined to a relative data file name.
inline std::string beside(const std::string& header, const std::string& name) {
  if (!name.empty() && name[0] == '/') return name;
  const auto slash = header.find_last_of('/');
  return slash == std::string::npos ? name : header.substr(0, slash + 1) + name;
}

}  // namespace strata::io::text
