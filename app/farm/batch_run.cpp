// Rendering one shard of a batch: its items in order, in one GL context, one executor per graph
// so that what the cache allows is reused (a gain sweep traces its passes once); a manifest
// line when an item starts and when it ends, a log per item, a progress line, a closing summary.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "anim/animation.h"
#include "batch/resume.h"
#include "batch/stale_temps.h"
#include "cli/pass_progress.h"
#include "cli/render_shot.h"
#include "cli/session.h"
#include "exec/executor.h"
#include "farm/batch.h"
#include "graph/graph_animation.h"
#include "nodes.h"

namespace fs = std::filesystem;

namespace strata::app {

namespace {

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// The array task that runs us, as scancel names it; "" outside Slurm.
std::string slurmTask() {
  const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (job && task) return std::string(job) + "_" + task;
  const char* id = std::getenv("SLURM_JOB_ID");
  return id ? id : "";
}

std::string seconds(double ms) {
  char buf[32];
  if (ms < 60e3)
    std::snprintf(buf, sizeof buf, "%.1f s", ms / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(ms / 60e3), int(ms / 1e3) % 60);
  return buf;
}

// The time the file system stamps now: what stale temporaries are compared with, so no clock
// of another host takes part.
fs::file_time_type fileSystemNow(const std::string& dir) {
  const fs::path stamp = fs::path(dir) / (".clock-" + hostName() + "-" + std::to_string(getpid()));
  std::ofstream(stamp) << "now";
  std::error_code ec;
  const auto t = fs::last_write_time(stamp, ec);
  fs::remove(stamp, ec);
  return t;
}

// Executed flags merged over an item's passes (a node ran if it ran in any), times summed.
void merge(std::vector<batch::NodeRecord>& into, const RunReport& r) {
  for (const auto& n : r.nodes) {
    auto it = std::find_if(into.begin(), into.end(), [&](auto& x) { return x.id == n.id; });
    if (it == into.end()) {
      into.push_back({n.id, n.type, n.executed, n.gpuMs, n.cpuMs});
      continue;
    }
    it->executed = it->executed || n.executed;
    it->gpuMs += n.gpuMs;
    it->cpuMs += n.cpuMs;
  }
}

// Reuse along the shot: the run of frames whose estimates the executor holds, and the frame it
// rendered last. A frame that follows it (the same graph and sweep values, the next frame by the
// shot's step) carries them on; any other starts a run of its own, with its warm-up.
struct ShotRun {
  bool on = false;
  size_t graph = 0;
  std::string suffix, size;
  uint32_t seed = 0;
  int64_t frame = 0, from = 0;
  bool follows(const batch::Item& it) const {
    return on && graph == it.graph && suffix == it.suffix && size == it.size && seed == it.seed &&
           frame + it.step == it.frame;
  }
};

std::string frameList(const std::vector<int64_t>& frames, int64_t step) {
  const std::string a = std::to_string(frames.front()), b = std::to_string(frames.back());
  if (frames.size() == 1) return "frame " + a;
  return "frames " + a + "-" + b + (step > 1 ? " (every " + std::to_string(step) + ")" : "");
}

class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(fileno(stderr))) {}
  void show(size_t at, const std::string& item, int pass, int passes) {
    if (!tty_) return;
    std::string eta;
    if (rendered_ > 0 && at < total_) {
      const double left = renderMs_ / rendered_ * double(total_ - at);
      eta = ", ~" + seconds(left) + " left";
    }
    std::fprintf(stderr, "\r\033[K[%zu/%zu] %s  pass %d/%d  (%d rendered, %d skipped, %d failed%s)",
                 at + 1, total_, item.c_str(), pass, passes, rendered_, skipped_, failed_,
                 eta.c_str());
    std::fflush(stderr);
  }
  void clear() {
    if (tty_) std::fprintf(stderr, "\r\033[K");
  }
  int rendered_ = 0, skipped_ = 0, failed_ = 0;
  double renderMs_ = 0;

 private:
  size_t total_;
  bool tty_;
};

}  // namespace

int renderShard(const BatchPlan& plan, batch::Shard shard, bool force, const WorkBudget& budget) {
  const batch::Range range = batch::shardRange(plan.items.size(), shard);
  const size_t count = range.last - range.first;
  const std::string shardText = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  const fs::path logs = fs::path(plan.batchDir) / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  for (size_t i = range.first; i < range.last; ++i)
    for (const auto& f : plan.items[i].files) fs::create_directories(fs::path(f).parent_path(), ec);
  std::unique_ptr<batch::ManifestWriter> manifest;
  try {
    manifest = std::make_unique<batch::ManifestWriter>(
        batch::manifestPath(plan.batchDir, shard.index, shard.count));
  } catch (const std::exception& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return 1;
  }
  const std::vector<batch::Entry> earlier = batch::readManifests(plan.batchDir);
  // A killed run's temporaries, of this shard's files only, go before anything renders.
  std::vector<std::string> mine;
  for (size_t i = range.first; i < range.last; ++i)
    mine.insert(mine.end(), plan.items[i].files.begin(), plan.items[i].files.end());
  const std::vector<std::string> removed =
      batch::removeStaleTemporaries(mine, fileSystemNow(plan.batchDir));
  const std::string host = hostName(), slurm = slurmTask();
  std::printf("batch %s: shard %s, items %zu..%zu of %zu, output %s\n", plan.jobs.name.c_str(),
              shardText.c_str(), range.first, range.last == 0 ? 0 : range.last - 1,
              plan.items.size(), plan.outputDir.c_str());
  for (const auto& f : removed)
    std::printf("removed a killed run's temporary file %s\n", f.c_str());
  std::fflush(stdout);

  std::unique_ptr<GpuSession> session;
  std::unique_ptr<Executor> exec;
  size_t execGraph = size_t(-1);
  batch::FileHashes hashes;
  Progress progress(count);
  PassProgress passes("  ");
  std::vector<std::string> failures;
  int64_t tick = 0;  // a new RunSettings::frame for every pass the executor runs, across items
  ShotRun shotRun;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = range.first; i < range.last; ++i) {
    const PlannedItem& it = plan.items[i];
    const size_t at = i - range.first;
    batch::Entry e;
    e.item = it.item.name;
    e.index = i;
    e.shard = shardText;
    e.host = host;
    e.pid = getpid();
    e.slurm = slurm;
    e.key = itemKeyOf(it, plan, hashes, &e.inputs);
    const batch::Verdict v = batch::decide(it.item.name, e.key, earlier, plan.outputDir);
    if (v.upToDate && !force) {
      ++progress.skipped_;
      progress.clear();
      std::printf("[%zu/%zu] %s: skipped (up to date)\n", at + 1, count, it.item.name.c_str());
      std::fflush(stdout);
      continue;
    }
    if (!session && !(session = GpuSession::open())) return 2;
    e.event = "started";
    e.time = batch::manifestTime();
    manifest->append(e);
    std::ofstream log(logs / (it.item.name + ".log"));
    log << "item " << it.item.name << " (" << i << " of " << plan.items.size() << "), shard "
        << shardText << "\nhost " << host << ", pid " << getpid()
        << (slurm.empty() ? "" : ", slurm " + slurm) << ", started " << e.time << "\n"
        << "graph " << it.graph.file << "\nbuild " << plan.build << "\nkey " << e.key << " ("
        << (force ? "forced" : v.why) << ")\nseed " << it.item.seed << ", passes " << it.item.passes
        << "\n";
    for (const auto& o : it.overrides) log << "set " << o << "\n";
    for (const auto& [f, h] : e.inputs) log << "input " << f << " " << h << "\n";
    for (const auto& f : removed)
      for (const auto& target : it.files)
        if (fs::path(f).parent_path() == fs::path(target).parent_path() &&
            batch::isTemporaryOf(fs::path(f).filename().string(), target))
          log << "removed a killed run's temporary file " << f << "\n";
    log.flush();

    const auto started = std::chrono::steady_clock::now();
    e.graph = it.graph.file;
    e.build = plan.build;
    e.overrides = it.overrides;
    e.seed = it.item.seed;
    e.passes = it.item.passes;
    e.size = it.item.size;
    try {
      log << "gl " << session->info().platform << ", " << session->info().renderer << "\n";
      const anim::Animation* shot =
          it.item.shot && it.graph.animation ? &*it.graph.animation : nullptr;
      const bool reuse = shot && it.item.reuse > 0;
      const bool follows = reuse && shotRun.follows(it.item);
      // A run of a shot with reuse starts from a fresh executor: no estimate of another run
      // (another sweep value, the frames before a gap) may be carried into it.
      if (!exec || execGraph != it.item.graph || (reuse && !follows)) {
        exec = std::make_unique<Executor>(session->gpu(), builtinRegistry());
        execGraph = it.item.graph;
      }
      // A shot's frame: its own seed from the item's and its number (never from the shard or
      // the order), and the frame and its track values in the header, as `render --shot` has.
      // With reuse the item's seed itself, as `render --shot` keeps the render's.
      const uint32_t seed =
          it.item.shot && !reuse ? anim::frameSeed(it.item.seed, it.item.frame) : it.item.seed;
      RunSettings rs = runSettingsFor(it.graph, seed, plan.outputDir);
      if (shot) rs.header = shotHeader(*shot, it.item.frame, it.item.seed);
      rs.frameTarget = it.item.passes;
      rs.work = budget;
      rs.observer = &passes;
      // The passes of one frame; with reuse, each draws the samples of its index in the shot.
      auto renderPasses = [&](const RunSettings& first, RunReport& last) {
        for (int pass = 0; pass < it.item.passes; ++pass) {
          progress.show(at, it.item.name, pass + 1, it.item.passes);
          RunSettings r = passOf(first, pass, it.item.passes);
          r.frame = int(tick++ % 1000000000);
          last = exec->run(r);
          passes.clear();
          merge(e.nodes, last);
        }
      };
      RunReport last;
      if (reuse) {
        bool continues = follows;
        if (!follows) {
          // The frames before the run, rendered first as its history and never written (the
          // graph at each of them: its tracks applied over this frame's).
          const std::vector<int64_t> warm =
              anim::warmupFrames(*shot, it.item.frame, it.item.step, it.item.warmup);
          shotRun = {true,
                     it.item.graph,
                     it.item.suffix,
                     it.item.size,
                     it.item.seed,
                     it.item.frame,
                     warm.empty() ? it.item.frame : warm.front()};
          if (!warm.empty()) {
            const std::string what = "reuse along the shot: " + frameList(warm, it.item.step) +
                                     " rendered first as history";
            progress.clear();
            std::printf("[%zu/%zu] %s: %s\n", at + 1, count, it.item.name.c_str(), what.c_str());
            std::fflush(stdout);
            log << what << "\n";
          }
          for (size_t w = 0; w < warm.size(); ++w) {
            Graph g = it.graph;
            if (const std::string err = applyAnimationFrame(g, builtinRegistry(), warm[w]);
                !err.empty())
              throw std::runtime_error("frame " + std::to_string(warm[w]) + ": " + err);
            exec->setGraph(g);
            RunSettings h = runSettingsFor(g, seed, plan.outputDir);
            h.work = budget;
            h.observer = &passes;
            setShotReuse(h, *shot, it.item.reuse, warm[w], it.item.passes, w > 0, shotRun.from);
            h.writeOutputs = false;
            RunReport ignored;
            renderPasses(h, ignored);
          }
          continues = !warm.empty();
        }
        setShotReuse(rs, *shot, it.item.reuse, it.item.frame, it.item.passes, continues,
                     shotRun.from);
        log << "reuse along the shot: " << it.item.reuse << " passes of history, from frame "
            << shotRun.from << "\n";
      }
      exec->setGraph(it.graph);
      renderPasses(rs, last);
      if (reuse) shotRun.frame = it.item.frame;
      e.samples = last.samples;
      for (const auto& f : last.files) e.outputs.push_back(batch::recordOf(f, plan.outputDir));
      e.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                 .count();
      e.event = "done";
      e.time = batch::manifestTime();
      manifest->append(e);
      ++progress.rendered_;
      progress.renderMs_ += e.ms;
      int ran = 0;
      for (const auto& n : e.nodes) ran += n.executed;
      progress.clear();
      std::printf("[%zu/%zu] %s: ok, %s, %d of %zu nodes ran\n", at + 1, count,
                  it.item.name.c_str(), seconds(e.ms).c_str(), ran, e.nodes.size());
      log << "node             type               executed     gpu ms     cpu ms\n";
      for (const auto& n : e.nodes) {
        char line[160];
        std::snprintf(line, sizeof line, "%-16s %-18s %-8s %10.2f %10.2f\n", n.id.c_str(),
                      n.type.c_str(), n.executed ? "yes" : "cached", n.gpuMs, n.cpuMs);
        log << line;
      }
      for (const auto& f : e.outputs) log << "wrote " << f.path << " (" << f.bytes << " bytes)\n";
      log << "done in " << seconds(e.ms) << "\n";
    } catch (const Cancelled& ex) {
      // Left as started: the manifest reads it as interrupted, like a killed run.
      passes.clear();
      progress.clear();
      std::printf("[%zu/%zu] %s: interrupted (Ctrl-C): %s\n", at + 1, count, it.item.name.c_str(),
                  ex.what());
      log << "interrupted (Ctrl-C): " << ex.what() << "\n";
      std::printf("%d rendered, %d skipped (up to date), %d failed, interrupted; shard %s\n",
                  progress.rendered_, progress.skipped_, progress.failed_, shardText.c_str());
      std::fflush(stdout);
      return kInterruptedExit;
    } catch (const std::exception& ex) {
      passes.clear();
      e.error = ex.what();
      e.event = "failed";
      e.time = batch::manifestTime();
      e.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                 .count();
      manifest->append(e);
      ++progress.failed_;
      progress.clear();
      std::printf("[%zu/%zu] %s: FAILED: %s\n", at + 1, count, it.item.name.c_str(), ex.what());
      log << "FAILED: " << ex.what() << "\n";
      failures.push_back(it.item.name + ": " + ex.what() + " (log " +
                         (logs / (it.item.name + ".log")).string() + ")");
      // Whatever the failed node left behind is dropped with its executor; the next item
      // starts clean (a shot's next frame with its warm-up).
      exec.reset();
      shotRun.on = false;
    }
    std::fflush(stdout);
  }
  progress.clear();
  const double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d rendered, %d skipped (up to date), %d failed; shard %s, %s\n", progress.rendered_,
              progress.skipped_, progress.failed_, shardText.c_str(), seconds(total).c_str());
  for (const auto& f : failures) std::printf("  failed %s\n", f.c_str());
  std::fflush(stdout);
  return progress.failed_ ? 1 : 0;
}

}  // namespace strata::app
