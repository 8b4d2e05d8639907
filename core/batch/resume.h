#pragma once
// Whether an item must render again. It is up to date when a finished manifest entry has its
// key — a hash of everything its pixels depend on: the build, the graph as rendered (overrides
// applied), the content of every input file, the seed, the accumulation passes — and every file
// that entry wrote is still there as it was written (same size, same modification time: a file a
// later render replaced, or one copied in from elsewhere, does not count).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "batch/manifest.h"

namespace strata::batch {

struct KeyParts {
  std::string build;
  std::string graphHash;                                    // of the graph as rendered
  std::vector<std::pair<std::string, std::string>> inputs;  // file → content hash
  uint32_t seed = 0;
  int passes = 0;
};
std::string itemKey(const KeyParts& k);

struct Verdict {
  bool upToDate = false;
  std::string why;  // for listings and logs: "up to date", "never rendered", "graph changed", ...
};

// `outputDir` resolves the entries' relative output paths.
Verdict decide(const std::string& item, const std::string& key, const std::vector<Entry>& entries,
               const std::string& outputDir);

// What a file is now, as a manifest records it (path relative to `outputDir` where inside).
OutputRecord recordOf(const std::string& file, const std::string& outputDir);

}  // namespace strata::batch
