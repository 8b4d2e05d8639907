#pragma once
// The exception every layer of strata throws for a problem it cannot collect (I/O, GL, bad
// data). It sits beneath graph, gl and io so that none of them depends on another for it; the
// message already carries its context (file, node, what would be valid).
#include <stdexcept>
#include <string>

namespace strata {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace strata
