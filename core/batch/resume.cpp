#include "batch/resume.h"

#include "batch/content_hash.h"

namespace fs = std::filesystem;

namespace strata::batch {

std::string itemKey(const KeyParts& k) {
  std::string text = "build=" + k.build + "\ngraph=" + k.graphHash + "\n";
  for (const auto& [path, hash] : k.inputs) text += "input " + path + "=" + hash + "\n";
  text += "seed=" + std::to_string(k.seed) + "\npasses=" + std::to_string(k.passes) + "\n";
  return hashText(text);
}

OutputRecord recordOf(const std::string& file, const std::string& outputDir) {
  OutputRecord r;
  const fs::path rel = fs::path(file).lexically_relative(outputDir);
  r.path = !rel.empty() && *rel.begin() != ".." ? rel.string() : file;
  std::error_code ec;
  r.bytes = fs::file_size(file, ec);
  if (ec) r.bytes = 0;
  const auto t = fs::last_write_time(file, ec);
  r.mtime = ec ? 0 : int64_t(t.time_since_epoch().count());
  return r;
}

Verdict decide(const std::string& item, const std::string& key, const std::vector<Entry>& entries,
               const std::string& outputDir) {
  Verdict v{false, "never rendered"};
  for (const auto& e : entries) {
    if (e.item != item) continue;
    if (e.event == "started" && v.why == "never rendered") v.why = "interrupted or still running";
    if (e.event == "failed") v.why = "failed last time";
    if (e.event != "done") continue;
    if (e.key != key) {
      v.why = "changed since it was rendered (graph, inputs, seed, passes or build)";
      continue;
    }
    bool intact = !e.outputs.empty();
    for (const auto& o : e.outputs) {
      const fs::path p =
          fs::path(o.path).is_absolute() ? fs::path(o.path) : fs::path(outputDir) / o.path;
      const OutputRecord now = recordOf(p.string(), outputDir);
      if (now.bytes != o.bytes || now.mtime != o.mtime) intact = false;
    }
    if (intact) return {true, "up to date"};
    v.why = "an output is missing or was replaced";
  }
  return v;
}

}  // namespace strata::batch
