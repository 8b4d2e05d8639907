#pragma once
// The Slurm adapter: it writes one `sbatch --array` script whose task K runs
// `strata batch JOBS --shard K/N`, submits it, and waits with squeue (there may be no
// accounting daemon, so no sacct) while the manifests say how far it got.
#include <string>
#include <vector>

#include "batch/slurm_args.h"
#include "farm/batch.h"

namespace strata::app {

// The batch script for shards `indices` of `tasks`. N is written into it: Slurm's
// SLURM_ARRAY_TASK_COUNT, _MIN and _MAX describe only the indices submitted.
std::string slurmScript(const BatchPlan& plan, int tasks, const std::vector<int>& indices,
                        bool force, const std::string& strataBinary,
                        const std::vector<std::string>& sbatchArgs, const WorkBudget& budget);

}  // namespace strata::app
