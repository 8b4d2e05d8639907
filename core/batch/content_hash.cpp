#include "batch/content_hash.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace strata::batch {

namespace {

// MurmurHash3's finalizer: every input bit reaches every output bit.
uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  return h ^ (h >> 33);
}

std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
  return buf;
}

}  // namespace

uint64_t hashBytes(const void* data, size_t size, uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint64_t h = mix(seed ^ 0x9e3779b97f4a7c15ULL) ^ size;
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ mix(w)) * 0x100000001b3ULL + 0x9e3779b97f4a7c15ULL;
  }
  uint64_t tail = 0;
  for (size_t k = 0; i + k < size; ++k) tail |= uint64_t(p[i + k]) << (8 * k);
  return mix(h ^ mix(tail ^ 0x27d4eb2f165667c5ULL));
}

std::string hashText(const std::string& text) {
  return hex(hashBytes(text.data(), text.size()));
}

std::string FileHashes::of(const std::string& path) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return "missing";
  const auto mtime = std::filesystem::last_write_time(path, ec);
  if (ec) return "missing";
  const auto key = std::make_tuple(path, size, int64_t(mtime.time_since_epoch().count()));
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  std::ifstream in(path, std::ios::binary);
  if (!in) return "missing";
  // Chunks hashed in turn, each chunk's hash seeding the next: the whole file, in constant memory.
  std::vector<char> buf(size_t(1) << 20);
  uint64_t h = size;
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const auto n = size_t(in.gcount());
    if (n == 0) break;
    h = hashBytes(buf.data(), n, h);
  }
  ++read_;
  return cache_[key] = hex(h);
}

}  // namespace strata::batch
