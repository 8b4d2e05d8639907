#include "farm/slurm.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <thread>

#include "base/atomic_file.h"

extern char** environ;

namespace fs = std::filesystem;

namespace strata::app {

using batch::arraySpec;
using batch::splitWords;

namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs a program (no shell) and returns its exit status, stdout and stderr together in `out`;
// -1 when it cannot be started.
int run(const std::vector<std::string>& argv, std::string& out) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  out.clear();
  if (rc != 0) {
    close(fds[0]);
    out = argv[0] + ": cannot run it (" + std::string(std::strerror(rc)) + ")";
    return -1;
  }
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, size_t(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string selfPath() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("strata") : p.string();
}

// Items of the submitted shards that have finished since `since`, for the progress line.
std::pair<int, int> finishedSince(const BatchPlan& plan, const std::vector<int>& indices, int tasks,
                                  const std::string& since) {
  int done = 0, failed = 0;
  for (const auto& e : batch::readManifests(plan.batchDir)) {
    if (e.time < since || e.index >= plan.items.size()) continue;
    const int k = batch::shardOf(e.index, plan.items.size(), tasks);
    if (std::find(indices.begin(), indices.end(), k) == indices.end()) continue;
    done += e.event == "done";
    failed += e.event == "failed";
  }
  return {done, failed};
}

}  // namespace

namespace {

// The shards render with the budgets the submission was given (the defaults need no words).
std::string budgetArgs(const WorkBudget& b) {
  std::string s;
  if (b.loopPasses != WorkBudget::kDefaultLoopPasses)
    s += " --loop-budget " + std::to_string(b.loopPasses);
  if (b.dispatchPasses != WorkBudget::kDefaultDispatchPasses)
    s += " --dispatch-budget " + std::to_string(b.dispatchPasses);
  return s;
}

}  // namespace

std::string slurmScript(const BatchPlan& plan, int tasks, const std::vector<int>& indices,
                        bool force, const std::string& strataBinary,
                        const std::vector<std::string>& sbatchArgs, const WorkBudget& budget) {
  std::string s = "#!/bin/sh\n";
  s += "# Written by `strata batch --slurm`: array task K renders shard K of " +
       std::to_string(tasks) + " of\n# " + plan.jobsPath + "\n";
  if (!sbatchArgs.empty()) {
    s += "# Submitted with:";
    for (const auto& a : sbatchArgs) s.append(" ").append(shellQuote(a));
    s += "\n";
  }
  s += "#SBATCH --job-name=strata-" + plan.jobs.name + "\n";
  s += "#SBATCH --array=" + arraySpec(indices) + "\n";
  s += "#SBATCH --output=" + (fs::path(plan.batchDir) / "slurm-%A_%a.out").string() + "\n";
  s += "# N is written here, not read from Slurm: SLURM_ARRAY_TASK_COUNT, _MIN and _MAX\n";
  s += "# describe only the indices submitted, so a resubmitted index alone would see N = 1.\n";
  s += "exec " + shellQuote(strataBinary) + " batch " + shellQuote(plan.jobsPath) + " -o " +
       shellQuote(plan.outputDir) + " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(tasks) +
       "\"" + (force ? " --force" : "") + budgetArgs(budget) + "\n";
  return s;
}

int submitToSlurm(const BatchPlan& plan, const BatchOptions& o) {
  std::vector<std::string> extra;
  if (auto e = splitWords(o.sbatch, extra); !e.empty()) {
    std::cerr << "strata: " << e << "\n";
    return 1;
  }
  const int items = int(plan.items.size());
  int tasks = o.tasks;
  if (tasks == 0 && o.missing) tasks = lastShardCount(plan);
  if (tasks == 0) tasks = std::min(items, 1000);
  if (!o.missing) tasks = std::min(tasks, items);
  std::vector<int> indices;
  if (o.missing) {
    indices = shardsWithWorkLeft(plan, tasks);
    if (indices.empty()) {
      std::printf("nothing to submit: every item is up to date\n");
      return 0;
    }
  } else {
    for (int k = 0; k < tasks; ++k) indices.push_back(k);
  }
  const std::string script =
      slurmScript(plan, tasks, indices, o.force, selfPath(), extra, o.budget);
  const std::string scriptPath = (fs::path(plan.batchDir) / "slurm.sh").string();
  std::vector<std::string> argv{"sbatch", "--parsable"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(scriptPath);
  if (o.dryRun) {
    std::printf("%s", script.c_str());
    std::printf("# would be written to %s and submitted with:\n#", scriptPath.c_str());
    for (const auto& a : argv) std::printf(" %s", shellQuote(a).c_str());
    std::printf("\n");
    return 0;
  }
  std::error_code ec;
  fs::create_directories(plan.batchDir, ec);
  try {
    writeTextAtomically(scriptPath, script);
  } catch (const std::exception& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return 1;
  }
  const std::string since = batch::manifestTime();
  std::string out;
  const int rc = run(argv, out);
  if (rc != 0) {
    std::cerr << "strata: sbatch failed: " << out
              << (out.empty() || out.back() != '\n' ? "\n" : "");
    return 1;
  }
  // --parsable prints "JOBID" or "JOBID;CLUSTER", after any warnings: the last such line.
  std::string job;
  size_t from = 0;
  while (from < out.size()) {
    const size_t nl = std::min(out.find('\n', from), out.size());
    const std::string id = out.substr(from, std::min(out.find(';', from), nl) - from);
    if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos) job = id;
    from = nl + 1;
  }
  if (job.empty()) {
    std::cerr << "strata: sbatch did not print a job id: " << out << "\n";
    return 1;
  }
  std::printf("submitted job %s: array %s of %d tasks (%d items), script %s\n", job.c_str(),
              arraySpec(indices).c_str(), tasks, items, scriptPath.c_str());
  std::fflush(stdout);
  if (o.noWait) {
    std::printf("follow it with: strata batch %s -o %s --status\n", plan.jobsPath.c_str(),
                plan.outputDir.c_str());
    return 0;
  }
  // Wait until squeue no longer lists the job; a finished job is soon unknown to squeue.
  std::pair<int, int> shown{-1, -1};
  for (int failures = 0;;) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const int q = run({"squeue", "-h", "-j", job, "-o", "%i %T"}, out);
    if (q != 0) {
      if (out.find("Invalid job id") != std::string::npos) break;
      if (++failures == 60) {
        std::cerr << "strata: squeue keeps failing (" << out
                  << "); the job runs on: follow it with "
                  << "--status\n";
        return 1;
      }
      continue;
    }
    failures = 0;
    const auto now = finishedSince(plan, indices, tasks, since);
    if (now != shown) {
      std::printf("  job %s: %d items done, %d failed so far\n", job.c_str(), now.first,
                  now.second);
      std::fflush(stdout);
      shown = now;
    }
    if (out.find_first_not_of(" \n") == std::string::npos) break;
  }
  std::printf("job %s finished\n", job.c_str());
  return printStatus(plan, tasks);
}

}  // namespace strata::app
