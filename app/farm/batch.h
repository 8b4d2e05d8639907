#pragma once
// strata batch: a jobs file planned whole (every item's graph applied and compiled, every file
// it writes known and checked) before anything renders; then rendered shard by shard, listed,
// reported from the manifests, or submitted to Slurm.
#include <optional>
#include <string>
#include <vector>

#include "batch/content_hash.h"
#include "batch/items.h"
#include "batch/jobs_file.h"
#include "batch/manifest.h"
#include "exec/work_plan.h"
#include "graph/graph.h"

namespace strata::app {

struct BatchOptions {
  std::string jobs;
  std::string outDir;  // -o; "" = the jobs file's `output:`, else a folder named after it
  std::string shard;   // "K/N"
  bool dryRun = false, force = false, status = false;
  bool slurm = false, noWait = false, missing = false;
  int tasks = 0;  // 0: one per item, at most 1000
  std::string sbatch;
  WorkBudget budget;  // --loop-budget, --dispatch-budget: how long one dispatch may run
};

struct PlannedItem {
  batch::Item item;
  Graph graph;                         // overrides applied; compiles
  std::vector<std::string> overrides;  // as applied: target=value
  std::vector<std::string> files;      // what it writes, absolute
  std::vector<std::string> inputs;     // files its resource nodes read, absolute
};

struct BatchPlan {
  batch::JobsFile jobs;
  std::string jobsPath;   // absolute
  std::string outputDir;  // absolute
  std::string batchDir;   // outputDir/<name>.batch: manifests, logs, Slurm scripts
  std::vector<PlannedItem> items;
  std::string build;  // build id: commit, uncommitted changes, shaders
};

// Prints every problem (deduplicated, file:line:col) and returns nullopt when there is one.
std::optional<BatchPlan> planBatch(const BatchOptions& o);

// What an item's pixels depend on; input files are hashed once per process.
std::string itemKeyOf(const PlannedItem& it, const BatchPlan& plan, batch::FileHashes& hashes,
                      std::vector<std::pair<std::string, std::string>>* inputs = nullptr);

// The build id: the commit the binary was built from (with a hash of uncommitted code changes)
// and a hash of the shaders it reads at run time.
std::string buildId();

// Ctrl-C stops at the next chunk of a pass: the item is left as started, which the manifest
// reads as interrupted (as a killed one), nothing of it is written, and the exit status is 130.
int renderShard(const BatchPlan& plan, batch::Shard shard, bool force, const WorkBudget& budget);
int listItems(const BatchPlan& plan, const std::optional<batch::Shard>& shard);
// Per item: done, failed, interrupted or running, never rendered; and the shards (of `shards`)
// with work left. Exit status 0 when every item is up to date.
int printStatus(const BatchPlan& plan, int shards);
// The shards of `shards` that hold an item not up to date.
std::vector<int> shardsWithWorkLeft(const BatchPlan& plan, int shards);
// The N of the manifests written last (what a resubmission of missing indices should use).
int lastShardCount(const BatchPlan& plan);

int submitToSlurm(const BatchPlan& plan, const BatchOptions& o);

}  // namespace strata::app
