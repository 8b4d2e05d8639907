// What a batch would do (--dry-run) and what it has done (--status), read from the manifests:
// no accounting daemon is needed, and the same answer comes from any machine that sees the
// output folder.
#include <cstdio>
#include <filesystem>

#include "batch/resume.h"
#include "farm/batch.h"

namespace fs = std::filesystem;

namespace strata::app {

namespace {

struct ItemState {
  bool upToDate = false;
  std::string text;
};

// The latest entry of each item decides what is said about it; ISO times sort as text, and
// within a second the order of the lines.
std::vector<ItemState> statesOf(const BatchPlan& plan, const std::vector<batch::Entry>& entries) {
  batch::FileHashes hashes;
  std::map<std::string, const batch::Entry*> latest;
  for (const auto& e : entries) {
    auto& l = latest[e.item];
    if (!l || e.time >= l->time) l = &e;
  }
  std::vector<ItemState> out;
  for (const auto& it : plan.items) {
    const std::string key = itemKeyOf(it, plan, hashes);
    const batch::Verdict v = batch::decide(it.item.name, key, entries, plan.outputDir);
    ItemState s{v.upToDate, "done"};
    const auto l = latest.find(it.item.name);
    if (v.upToDate) {
      s.text = "done";
    } else if (l == latest.end()) {
      s.text = "never rendered";
    } else if (l->second->event == "started") {
      s.text = "started " + l->second->time + " on " + l->second->host +
               (l->second->slurm.empty() ? "" : " (slurm " + l->second->slurm + ")") +
               ", no end yet: still running, or killed";
    } else if (l->second->event == "failed") {
      s.text = "failed: " + l->second->error;
    } else {
      s.text = v.why;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

int lastShardCount(const BatchPlan& plan) {
  int n = 0;
  fs::file_time_type newest{};
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(plan.batchDir, ec)) {
    int k = 0, count = 0;
    if (std::sscanf(f.path().filename().c_str(), "manifest.%d-of-%d.jsonl", &k, &count) != 2)
      continue;
    const auto t = fs::last_write_time(f.path(), ec);
    if (!ec && (n == 0 || t > newest)) {
      newest = t;
      n = count;
    }
  }
  return n;
}

std::vector<int> shardsWithWorkLeft(const BatchPlan& plan, int shards) {
  const auto states = statesOf(plan, batch::readManifests(plan.batchDir));
  std::vector<int> left;
  for (size_t i = 0; i < states.size(); ++i) {
    if (states[i].upToDate) continue;
    const int k = batch::shardOf(i, states.size(), shards);
    if (left.empty() || left.back() != k) left.push_back(k);
  }
  return left;
}

int listItems(const BatchPlan& plan, const std::optional<batch::Shard>& shard) {
  const auto states = statesOf(plan, batch::readManifests(plan.batchDir));
  const batch::Range r =
      shard ? batch::shardRange(plan.items.size(), *shard) : batch::Range{0, plan.items.size()};
  std::printf("%s: %zu items, output %s\n", plan.jobsPath.c_str(), plan.items.size(),
              plan.outputDir.c_str());
  if (shard)
    std::printf("shard %d/%d: items %zu..%zu\n", shard->index, shard->count, r.first,
                r.last == 0 ? 0 : r.last - 1);
  int toRender = 0;
  for (size_t i = r.first; i < r.last; ++i) {
    const PlannedItem& p = plan.items[i];
    toRender += !states[i].upToDate;
    std::printf(
        "[%zu] %s: %s\n", i, p.item.name.c_str(),
        states[i].upToDate ? "skip (up to date)" : ("render (" + states[i].text + ")").c_str());
    std::printf("    graph %s, seed %u, passes %d\n", p.graph.file.c_str(), p.item.seed,
                p.item.passes);
    for (const auto& o : p.overrides) std::printf("    set %s\n", o.c_str());
    for (const auto& f : p.files)
      std::printf("    -> %s\n", fs::path(f).lexically_relative(plan.outputDir).c_str());
  }
  std::printf("%d to render, %zu up to date\n", toRender, (r.last - r.first) - toRender);
  return 0;
}

int printStatus(const BatchPlan& plan, int shards) {
  const auto states = statesOf(plan, batch::readManifests(plan.batchDir));
  int done = 0, failed = 0, started = 0, never = 0, outdated = 0;
  for (size_t i = 0; i < states.size(); ++i) {
    const auto& s = states[i];
    if (s.upToDate) {
      ++done;
      continue;
    }
    if (s.text.rfind("failed", 0) == 0)
      ++failed;
    else if (s.text.rfind("started", 0) == 0)
      ++started;
    else if (s.text == "never rendered")
      ++never;
    else
      ++outdated;
    std::printf("[%zu] %s: %s\n", i, plan.items[i].item.name.c_str(), s.text.c_str());
  }
  std::printf(
      "%zu items: %d done, %d failed, %d started without an end, %d never rendered, %d "
      "out of date\n",
      states.size(), done, failed, started, never, outdated);
  if (done == int(states.size())) return 0;
  if (shards > 0) {
    std::string list;
    for (int k : shardsWithWorkLeft(plan, shards))
      list.append(list.empty() ? "" : ",").append(std::to_string(k));
    std::printf("shards with work left (of %d): %s\n", shards, list.c_str());
  }
  return 1;
}

}  // namespace strata::app
