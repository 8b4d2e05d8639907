#pragma once
#include <CLI/CLI.hpp>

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

}  // namespace strata::app
