// strata: render, validate, compare and benchmark Monte-Carlo volume graphs.
#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App cli{"strata: Monte-Carlo volume rendering as a graph of passes"};
  cli.require_subcommand(1);
  int exitCode = 0;
  strata::app::addRenderCommand(cli, exitCode);
  strata::app::addValidateCommand(cli, exitCode);
  strata::app::addCompareCommand(cli, exitCode);
  strata::app::addBenchCommand(cli, exitCode);
  strata::app::addReferenceCommand(cli, exitCode);
  strata::app::addTestCommand(cli, exitCode);
  strata::app::addNodesCommand(cli, exitCode);
  strata::app::addBatchCommand(cli, exitCode);
  strata::app::addInfoCommand(cli, exitCode);
#ifdef STRATA_HAVE_EDITOR
  strata::app::addEditCommand(cli, exitCode);
#endif
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  return exitCode;
}
