#include "graph/diagnostics.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace strata {

std::string Diagnostic::format() const {
  std::ostringstream s;
  if (!loc.file.empty()) {
    s << loc.file;
    if (loc.line > 0) s << ':' << loc.line << ':' << loc.column;
    s << ": ";
  }
  if (!node.empty()) s << "node '" << node << "': ";
  s << message;
  return s.str();
}

void Diagnostics::error(SourceLoc loc, std::string node, std::string message) {
  items_.push_back({std::move(loc), std::move(node), std::move(message)});
}

std::string Diagnostics::str() const {
  std::string out;
  for (const auto& d : items_) out += d.format() + "\n";
  return out;
}

static size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t bestDist = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < bestDist) {
      bestDist = d;
      best = c;
    }
  }
  return best;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closestMatch(word, candidates);
  if (!best.empty()) return " \xE2\x80\x94 did you mean '" + best + "'?";
  std::string list;
  for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
  return list.empty() ? std::string() : "; valid: " + list;
}

}  // namespace strata
