#pragma once
// A batch's record of what happened, one JSON object a line (JSON Lines), one file per shard:
// tasks running at once on a shared file system never write the same file, and a line torn by
// a killed task is skipped when read. Resume, `--status` and the tests read it.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace strata::batch {

struct NodeRecord {
  std::string id, type;
  bool executed = false;  // false: served from the executor's cache
  double gpuMs = 0, cpuMs = 0;
};

struct OutputRecord {
  std::string path;  // relative to the output folder
  uint64_t bytes = 0;
  int64_t mtime = 0;  // the file system's modification time, in its clock's ticks
};

struct Entry {
  std::string event;  // "started", then "done" or "failed"
  std::string item;
  size_t index = 0;
  std::string shard;  // "K/N"
  std::string host;
  int64_t pid = 0;
  std::string slurm;  // "JOB_TASK" when Slurm runs it: what scancel takes
  std::string time;   // UTC, ISO 8601
  std::string key;    // what the pixels depend on (resume compares it)
  // done and failed:
  std::string build;
  std::string graph, graphHash;
  std::vector<std::pair<std::string, std::string>> inputs;  // file → content hash
  std::vector<std::string> overrides;                       // target=value, in order
  uint32_t seed = 0;
  int passes = 0;  // progressive accumulation passes (`frames` in manifests before shots)
  std::string size;
  std::map<std::string, int64_t> samples;
  std::vector<NodeRecord> nodes;
  std::vector<OutputRecord> outputs;
  double ms = 0;
  std::string error;
};

std::string toJsonLine(const Entry& e);  // one line, no newline
// False for a line that is not a whole entry (torn by a kill, or not ours).
bool parseJsonLine(const std::string& line, Entry& out);

// Now, as Entry::time holds it: UTC, ISO 8601 to the second, so times compare as text (the
// Slurm waiter counts the items done since it submitted).
std::string manifestTime();

// The manifest file of shard K/N inside a batch folder, and every entry of every manifest there.
std::string manifestPath(const std::string& batchDir, int shard, int shards);
std::vector<Entry> readManifests(const std::string& batchDir);

// Appends whole lines with one write(2) each on a file opened O_APPEND, so a reader never sees
// half a line from a live writer and a second writer (a resubmitted task) interleaves by line.
class ManifestWriter {
 public:
  explicit ManifestWriter(const std::string& path);  // throws Error
  ~ManifestWriter();
  ManifestWriter(const ManifestWriter&) = delete;
  ManifestWriter& operator=(const ManifestWriter&) = delete;
  void append(const Entry& e);  // throws Error
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace strata::batch
