#pragma once
#include <CLI/CLI.hpp>

#include "exec/work_plan.h"

namespace strata::app {

// Each command registers itself on the CLI; its callback sets exitCode.
void addRenderCommand(CLI::App& cli, int& exitCode);
void addValidateCommand(CLI::App& cli, int& exitCode);
void addCompareCommand(CLI::App& cli, int& exitCode);
void addBenchCommand(CLI::App& cli, int& exitCode);
void addNodesCommand(CLI::App& cli, int& exitCode);
void addReferenceCommand(CLI::App& cli, int& exitCode);
void addTestCommand(CLI::App& cli, int& exitCode);
void addEditCommand(CLI::App& cli, int& exitCode);  // only with STRATA_HAVE_EDITOR
void addBatchCommand(CLI::App& cli, int& exitCode);
void addInfoCommand(CLI::App& cli, int& exitCode);

// --loop-budget and --dispatch-budget (docs/work-budgets.md) into `budget`; the command's
// callback checks the pair with checkWorkBudget.
void addWorkBudgetOptions(CLI::App* cmd, WorkBudget& budget);

}  // namespace strata::app
