#pragma once
// The Slurm adapter: it writes one `sbatch --array` script whose task K runs
// `strata batch JOBS --shard K/N`, submits it, and waits with squeue (there may be no
// accounting daemon, so no sacct) while the manifests say how far it got.
#include <string>
#include <vector>

#include "batch.h"

namespace strata::app {

// "0-2", "1,4-6": Slurm's --array syntax for sorted indices.
std::string arraySpec(const std::vector<int>& indices);

// Shell-like words: blanks separate, '…' and "…" quote, \ escapes. "" or what is wrong.
std::string splitWords(const std::string& text, std::vector<std::string>& words);

// The batch script for shards `indices` of `tasks`. N is written into it: Slurm's
// SLURM_ARRAY_TASK_COUNT, _MIN and _MAX describe only the indices submitted.
std::string slurmScript(const BatchPlan& plan, int tasks, const std::vector<int>& indices,
                        bool force, const std::string& strataBinary,
                        const std::vector<std::string>& sbatchArgs, const WorkBudget& budget);

}  // namespace strata::app
