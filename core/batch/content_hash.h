#pragma once
// Content hashes for resuming: of text (a graph as rendered) and of input files (volumes,
// environment maps). A file is hashed once per process and kept by path, size and modification
// time, so a sweep of a thousand items over one 100 MB volume reads it once.
#include <cstdint>
#include <map>
#include <string>
#include <tuple>

namespace strata::batch {

// 64-bit, fast (eight bytes a step), not cryptographic: it tells versions of a file apart.
uint64_t hashBytes(const void* data, size_t size, uint64_t seed = 0);
std::string hashText(const std::string& text);  // 16 hex digits

class FileHashes {
 public:
  // 16 hex digits, or "missing" when the file cannot be read.
  std::string of(const std::string& path);
  int filesRead() const { return read_; }  // how many times a file was actually read

 private:
  std::map<std::tuple<std::string, uintmax_t, int64_t>, std::string> cache_;
  int read_ = 0;
};

}  // namespace strata::batch
