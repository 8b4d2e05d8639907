#pragma once
// Errors that carry their context: file, line, column and node id, so a user can find the
// offending line without reading code.
#include <string>
#include <vector>

#include "base/error.h"

namespace strata {

struct SourceLoc {
  std::string file;
  int line = 0;  // 1-based; 0 = unknown
  int column = 0;
};

struct Diagnostic {
  SourceLoc loc;
  std::string node;  // node id, empty when the problem is not inside a node
  std::string message;
  std::string format() const;
};

// Collects every problem found in one pass, so the user sees all errors of a graph at once.
class Diagnostics {
 public:
  void error(SourceLoc loc, std::string node, std::string message);
  bool ok() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string str() const;  // one formatted line per error

 private:
  std::vector<Diagnostic> items_;
};

// "did you mean" support: the closest candidate within a small edit distance, or "".
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);
// " — did you mean 'x'?" or "; valid: a, b, c" when nothing is close.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace strata
