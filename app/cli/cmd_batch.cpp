// strata batch JOBS.yaml: a jobs file rendered item by item, resumable, sharded, on Slurm.
#include <iostream>

#include "cli/commands.h"
#include "farm/batch.h"

namespace strata::app {

namespace {

const char* kFooter = R"(
A jobs file (YAML, `strata-jobs: 1`; paths relative to it):
  graphs: [a.yaml, {path: b.yaml, name: b-hq, set: {beauty.diffuse_samples: 64}}]
  set:                                   # every graph: node.param or a layer's attribute
    cam.elevation: 10
    comp.layers[beauty.specular].gain: 0.8
  size: 256x256        passes: 8 (progressive)      seed: 1 | per-item
  vary:                                  # sweeps: their product, the last key fastest
    surf.kd: [0.7, 0.85]
    comp.layers.1.gain: [0, 0.5, 1]
  turntable: {views: 36, degrees: 360, camera: cam}
  output: DIR          name: NAME
Items are named from their values (head_kd-0.7_gain-0.5_0003) and write their own files;
an item whose outputs and manifest entry match is skipped. Manifests (JSON Lines, one per
shard), logs and Slurm scripts go to DIR/NAME.batch/. `passes` was `frames` before shots
existed; `frames` still works. See docs/batch.md.
)";

}  // namespace

void addBatchCommand(CLI::App& cli, int& exitCode) {
  auto o = std::make_shared<BatchOptions>();
  auto* cmd = cli.add_subcommand("batch", "Render a jobs file: sweeps, turntables, shards, Slurm");
  cmd->add_option("jobs", o->jobs, "jobs file (YAML)")->required();
  cmd->add_option(
      "-o,--output", o->outDir,
      "output folder (default: the jobs file's 'output', else a folder named after it)");
  addWorkBudgetOptions(cmd, o->budget);
  cmd->add_option("--shard", o->shard, "render only task K of N (K from 0 to N-1)");
  cmd->add_flag("--dry-run", o->dryRun, "list the items (with --slurm: print the script)");
  cmd->add_flag("--force", o->force, "render items even when they are up to date");
  cmd->add_flag("--status", o->status, "what the manifests say: done, failed, running, missing");
  cmd->add_flag("--slurm", o->slurm, "submit one sbatch --array job: task K renders shard K");
  cmd->add_option("--tasks", o->tasks, "array tasks (shards) for --slurm (default: one per item)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--sbatch", o->sbatch, "more sbatch arguments, e.g. \"--gres=gpu:1 -p gpu\"");
  cmd->add_flag("--no-wait", o->noWait, "with --slurm: print the job id and return");
  cmd->add_flag("--missing", o->missing,
                "with --slurm: submit only the array indices that have items left to render");
  cmd->footer(kFooter);
  cmd->callback([o, &exitCode] {
    auto fail = [&](const std::string& why) {
      std::cerr << "strata batch: " << why << "\n";
      exitCode = 1;
    };
    if (const std::string bad = checkWorkBudget(o->budget); !bad.empty()) return fail(bad);
    std::optional<batch::Shard> shard;
    if (!o->shard.empty()) {
      batch::Shard s;
      if (auto e = batch::parseShard(o->shard, s); !e.empty()) return fail(e);
      shard = s;
    }
    if (o->slurm && shard)
      return fail("--shard and --slurm do not go together: with --slurm, task K renders shard K");
    if (!o->slurm && (!o->sbatch.empty() || o->noWait || o->missing || (o->tasks && !o->status)))
      return fail(
          "--tasks, --sbatch, --no-wait and --missing go with --slurm (--tasks also with "
          "--status)");
    if (o->status && (o->slurm || shard || o->dryRun || o->force))
      return fail("--status only reads the manifests: it takes -o and --tasks alone");
    const auto plan = planBatch(*o);
    if (!plan) {
      exitCode = 1;
      return;
    }
    if (o->status)
      exitCode = printStatus(*plan, o->tasks ? o->tasks : lastShardCount(*plan));
    else if (o->slurm)
      exitCode = submitToSlurm(*plan, *o);
    else if (o->dryRun)
      exitCode = listItems(*plan, shard);
    else
      exitCode = renderShard(*plan, shard.value_or(batch::Shard{}), o->force, o->budget);
  });
}

}  // namespace strata::app
