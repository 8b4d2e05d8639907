#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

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

// An option renamed, its old name still read: `name` in --help, `oldName` hidden (CLI11's
// empty group), both into one value. Accumulation passes were called frames before shots gave
// "frame" its own meaning, so scripts written then say --frames. checkRenamed, in the
// command's callback, tells the user.
struct RenamedOption {
  CLI::Option* now = nullptr;
  CLI::Option* old = nullptr;
  std::string name, oldName;
  std::string meaning;  // what the value counts, for the note: "progressive accumulation passes"
  RenamedOption& check(const CLI::Validator& v) {
    now->check(v);
    old->check(v);
    return *this;
  }
};

template <typename T>
RenamedOption addRenamedOption(CLI::App* cmd, const std::string& name, const std::string& oldName,
                               T& value, const std::string& help, const std::string& meaning) {
  CLI::Option* now = cmd->add_option(name, value, help);
  CLI::Option* old = cmd->add_option(oldName, value, "the old name of " + name)->group("");
  return {now, old, name, oldName, meaning};
}

// A note on stderr for each old name given ("note: --frames is now --passes (...); --frames
// still works"). Returns what is wrong, "" when nothing: both names of one option given.
std::string checkRenamed(const std::vector<RenamedOption>& options);

}  // namespace strata::app
